"""The anomaly flagger on synthetic sweeps (SYNTHETIC data, made up here for the test only):
known anomalies must be found, and none invented."""

import numpy as np
import pytest

from mixwet.analysis.anomalies import _loo_predict, flag_anomalies
from mixwet.analysis.grids import seed_grid
from mixwet.errors import InputError

# the seed's smooth-surface grid (seed paper, Figs. 4-7 captions), as fractions
X = seed_grid("smooth") / 100.0


def smooth(x):
    # a smooth, curved synthetic deviation curve, positive on [0, 1]
    return 0.04 + 0.3 * x - 0.25 * x**2 + 0.05 * np.sin(3 * x)


def test_grid_is_the_seeds():
    # seed: 12,14,16,18,19,20,21,22,24,26,28 % plus 0..100 % in steps of 10
    assert seed_grid("smooth").tolist() == [0, 10, 12, 14, 16, 18, 19, 20, 21, 22, 24, 26, 28,
                                            30, 40, 50, 60, 70, 80, 90, 100]
    # grooved: 0..100 % in steps of 10 plus 12..21 % (Figs. 10, 11 captions)
    assert seed_grid("grooved").tolist() == [0, 10, 12, 14, 16, 18, 19, 20, 21, 30, 40, 50, 60,
                                             70, 80, 90, 100]


def test_sign_flips_of_the_seed_found():
    y = smooth(X)
    y[X == 0.21] *= -1
    y[X == 0.40] *= -1
    f = flag_anomalies(X, y)
    assert X[f.flag].tolist() == [0.21, 0.40]
    assert "changes sign" in f.reason[int(np.flatnonzero(X == 0.21)[0])]
    assert not f.outlier_test  # no uncertainty given: the k-sigma test is not applied


def test_end_point_sign_flip_found():
    # the seed's grooved deviation also changes sign at 100 %
    y = smooth(X)
    y[-1] = -0.05
    f = flag_anomalies(X, y)
    assert X[f.flag].tolist() == [1.0]


def test_no_sign_flags_on_smooth_or_on_a_monotone_crossing():
    assert not flag_anomalies(X, smooth(X)).flag.any()
    # a smooth change of regime (positive then negative) is not an isolated flip
    assert not flag_anomalies(X, 0.3 - X).flag.any()


def test_noise_only_sets_invent_nothing():
    # 30 seeded synthetic noisy sets on a smooth curve; k=4 so that the chance of a pure-noise
    # excursion over all 630 points is ~4% for Gaussian z (P(|z|>4)=6.3e-5 per point); the
    # seeds are fixed, so the test is deterministic.
    u = 0.002
    for seed in range(30):
        rng = np.random.default_rng(seed)
        y = smooth(X) + rng.normal(0, u, X.size)
        f = flag_anomalies(X, y, u, k=4.0)
        assert f.outlier_test
        assert not f.flag.any(), (seed, [r for r in f.reason if r])


def test_zscores_are_standard_normal_on_noise():
    # the combined standard deviation must be right, not just large: pooled z over many
    # seeded sets has unit spread (within 10%: 2100 samples give ~2% sampling error)
    u = 0.002
    zs = []
    for seed in range(100):
        rng = np.random.default_rng(1000 + seed)
        f = flag_anomalies(X, smooth(X) + rng.normal(0, u, X.size), u, k=10.0)
        zs.append(f.zscore)
    z = np.concatenate(zs)
    z = z[np.isfinite(z)]  # the two end points are not tested (extrapolation)
    assert z.size == 100 * (X.size - 2)
    # within 10 %: 1900 samples give ~2 % sampling error; the Birge rescaling must (almost)
    # never act on pure noise
    assert abs(np.std(z) - 1.0) < 0.1


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_known_outliers_found_and_only_they(seed):
    u = 0.002
    i21, i50 = int(np.flatnonzero(X == 0.21)[0]), int(np.flatnonzero(X == 0.50)[0])
    # combined standard deviation (measurement + local-fit prediction) at each point; it is
    # 1.2 u in the dense 12-28 % cluster and 1.3 u at 50 % on this grid
    _, var = _loo_predict(X, 0 * X, np.full(X.size, u), np.ones(X.size, bool), 2, 6)
    sd = np.sqrt(u**2 + var)
    rng = np.random.default_rng(seed)
    y = smooth(X) + rng.normal(0, u, X.size)
    # anomalies of 8 combined standard deviations: found at k = 4 unless noise moves them by
    # 4 sd (probability ~3e-5 per point)
    y[i21] += 8 * sd[i21]  # inside the dense cluster
    y[i50] -= 8 * sd[i50]  # on the coarse part of the grid
    f = flag_anomalies(X, y, u, k=4.0, sign=False)
    assert f.indices.tolist() == [i21, i50]
    assert "smooth fit" in f.reason[i21] and f.zscore[i21] > 4 and f.zscore[i50] < -4


def test_adjacent_outliers_do_not_mask_each_other():
    u = 0.001
    y = smooth(X).copy()
    i19, i20 = int(np.flatnonzero(X == 0.19)[0]), int(np.flatnonzero(X == 0.20)[0])
    y[i19] += 10 * u
    y[i20] += 10 * u
    f = flag_anomalies(X, y, u, k=4.0, sign=False)
    assert f.indices.tolist() == [i19, i20]


def test_insignificant_sign_flip_ignored_with_uncertainty():
    y = np.full(X.size, 0.01)
    y[8] = -0.001  # opposite sign but only 0.5 sigma from zero
    assert not flag_anomalies(X, y, 0.002, outlier=False).flag.any()
    y[8] = -0.01   # 5 sigma from zero: a real sign change
    assert flag_anomalies(X, y, 0.002, outlier=False).indices.tolist() == [8]
    # both tests together: one point, two reasons
    f = flag_anomalies(X, y, 0.002, k=4.0)
    assert f.indices.tolist() == [8] and "sign" in f.reason[8] and "smooth fit" in f.reason[8]


def test_input_order_does_not_matter():
    y = smooth(X)
    y[8] = -0.1
    perm = np.random.default_rng(5).permutation(X.size)
    f1 = flag_anomalies(X, y)
    f2 = flag_anomalies(X[perm], y[perm])
    assert f2.flag.tolist() == f1.flag[perm].tolist()


@pytest.mark.parametrize("kw", [dict(k=0), dict(degree=5), dict(neighbours=2), dict(uncertainty=-1.0)])
def test_bad_parameters(kw):
    with pytest.raises(InputError):
        flag_anomalies(X, smooth(X), **kw)


def test_bad_arrays():
    with pytest.raises(InputError):
        flag_anomalies([0.1, 0.1, 0.2], [1, 2, 3])
    with pytest.raises(InputError):
        flag_anomalies([0.1, 0.2, 0.3], [1, np.nan, 3])
    with pytest.raises(InputError):
        flag_anomalies([0.1, 0.2, 0.3], [1, 2])


def test_steep_smooth_sweep_is_not_an_anomaly():
    # SYNTHETIC: a smooth but steep curve (like a diameter approaching complete wetting) on the
    # seed's coarse-at-the-end grid, with a small uncertainty: the local quadratic cannot follow
    # it near the pole, which must make those points untested, not flagged
    y = 1.0 / (1.08 - X)
    f = flag_anomalies(X, y, 1e-3, k=3.0)
    assert not f.flag.any()
    assert np.isnan(f.zscore[-3:]).all()  # near the pole: the local model is in doubt
    # ... while a real anomaly in the well-sampled part is still found
    y[8] += 0.05  # 50 uncertainties at 21 %
    f = flag_anomalies(X, y, 1e-3, k=3.0)
    assert f.indices.tolist() == [8]


def test_values_below_zero_tol_have_no_sign():
    # SYNTHETIC: a pure end that is zero up to round-off (-1e-12) next to positive values is
    # an end-point "sign change" without zero_tol, and none with it
    y = smooth(X)
    y[0] = -1e-12
    assert flag_anomalies(X, y).indices.tolist() == [0]
    assert not flag_anomalies(X, y, zero_tol=1e-9).flag.any()
    with pytest.raises(InputError):
        flag_anomalies(X, y, zero_tol=-1.0)


def test_zero_tol_per_point():
    # SYNTHETIC: a dip to -0.02 at one point; a point's own bound decides whether it has a
    # sign: 0.03 there takes it (no flag), 0.01 there leaves it (flagged), whatever the others'
    y = smooth(X)
    y[8] = -0.02
    loose = np.full(len(X), 1e-3)
    loose[8] = 0.03
    assert not flag_anomalies(X, y, zero_tol=loose).flag.any()
    tight = np.full(len(X), 0.05)
    tight[8] = 0.01
    tight[[7, 9]] = 1e-3        # the neighbours keep their signs
    assert flag_anomalies(X, y, zero_tol=tight).indices.tolist() == [8]
    with pytest.raises(InputError, match="zero_tol"):
        flag_anomalies(X, y, zero_tol=[0.1, 0.2])
