"""Newton-KKT minimiser of the drop energy at exact volume.

Unknowns: one scalar s_i per vertex, X = X0 + s D (fixed unit directions D, see
:mod:`.build`). All quantities are dimensionless (length V^(1/3), tension gamma_lv):

    E(s) = A_lv + c * int z dV + E_wall,     subject to  V(s) = V0,

with c = rho g V^(2/3) / gamma_lv (the Bond number). Newton steps solve the bordered KKT
system [[H_E - p H_V, gV], [gV^T, 0]] (an L D L^T factorisation by QDLDL, its AMD order
computed once per sparsity pattern and thread; a pivoted LU where it meets a zero pivot;
once the residual is below 1e-3 the last factorisation is reused for chord steps while they
contract by 10x or more); every trial point is projected back to the exact volume (the root of the
cubic V(s + beta d), or secant steps on grooves); a backtracking line search on E (on the
volume manifold) guards the step, with a Levenberg shift and a projected-gradient step as
fallbacks.
Convergence means the projected gradient |g_E - p g_V| has fallen to round-off level
(``gtol`` relative to |g_E|), i.e. the discretisation's own minimum.
"""

from __future__ import annotations

import math
import threading

import numpy as np

from ...errors import ConvergenceError, InputError
from .geometry import AREA, GRAVITY, VOLUME, axis_gradient, cross_rows, dot_rows, in_moves, total
from .wall import WallField, wall_energy, wall_terms

__all__ = ["DropProblem", "minimise", "newton_gtol"]

# relative volume error that counts as exact (round-off of the triangle sum; the issue's
# bar is 1e-10)
_VTOL = 1e-14

# Above this length vector dot products are summed by einsum instead of BLAS: OpenBLAS
# threads its ddot from ~2e4 entries, which cost 4-8 ms per product on the busy 2-core
# machine (einsum: 0.02-0.08 ms) and makes the rounding depend on the thread count.
_BLAS_DOT_MAX = 8192


def _vdot(a, b):
    """a . b of two 1-D arrays (BLAS below _BLAS_DOT_MAX entries, else einsum)."""
    return a @ b if len(a) < _BLAS_DOT_MAX else np.einsum("i,i->", a, b)


def _norm(a):
    """|a| as np.linalg.norm computes it (sqrt(a . a)), with the dot of :func:`_vdot`."""
    return math.sqrt(_vdot(a, a))


_K1 = np.array([1, 2, 0])   # corner k -> k + 1 (mod 3)
_K2 = np.array([2, 0, 1])   # corner k -> k + 2 (mod 3)


class DropProblem:
    """Energy, volume and their derivatives in the vertex-move coordinates s."""

    def __init__(self, X0, D, T, line, bond: float, wall: WallField, V0: float, groove=None,
                 tie=None):
        """``tie`` (optional, flat substrates): the unknown of every vertex, a vertex that
        shares another's move amplitude (:mod:`.mirror`'s points on the plane below a
        vertex, a sextant's feet in the next sextant) indexing that vertex's; the unknowns
        are the first ``max(tie) + 1`` vertices, tied to themselves."""
        self.X0, self.D, self.T, self.line = X0, D, T, line
        self.bond, self.wall, self.V0 = float(bond), wall, float(V0)
        self.groove = groove
        if tie is not None and groove is not None:
            raise InputError("tie", "an array", "None on grooves (the line rides on z = f(y))")
        self._tie = tie
        self.N = len(X0) if tie is None else int(tie.max()) + 1
        M = len(T)
        Tu = T if tie is None else tie[T]        # triangles in unknowns (gradient scatter)
        if groove is not None:
            online = np.zeros(self.N, bool)
            online[line] = True
            self._band = T[online[T].any(1)]
        self._Dt = D[T]                                            # (M, 3, 3)
        self._rows = np.broadcast_to(Tu[:, :, None], (M, 3, 3)).ravel()
        self._cols = np.broadcast_to(Tu[:, None, :], (M, 3, 3)).ravel()
        self._Tu = Tu
        e = np.stack([line, np.concatenate((line[1:], line[:1]))], 1)   # (i, i + 1)
        self._Dl = D[e][:, :, :2]                                  # (m, 2, 2)
        eu = e if tie is None else tie[e]
        self._lrows = np.broadcast_to(eu[:, :, None], (len(e), 2, 2)).ravel()
        self._lcols = np.broadcast_to(eu[:, None, :], (len(e), 2, 2)).ravel()
        self._Dline = D[line, :2]
        # the unknowns the line's moves act on (with ties, one may take several vertices)
        self._line_u = line if tie is None else tie[line]
        self._line_shared = len(np.unique(self._line_u)) < len(line)
        # per-topology constants of the fused kernel (fixed directions D, flat substrate),
        # coordinate-major ((3 xyz, N) positions, (3 xyz, 3 corners, M) per-triangle data,
        # so that its products run over contiguous rows): corner k's pair (k+1, k+2) cross
        # products of the move directions, and the constant parts of the gravity Hessian
        # (see geometry.GRAVITY)
        self._X0c = np.ascontiguousarray(X0.T)
        self._Dc = np.ascontiguousarray(D.T)
        self._TT = np.ascontiguousarray(T.T)
        self._TTu = np.ascontiguousarray(Tu.T)
        self._TTf = self._TTu.ravel()
        Dtc = self._Dtc = self._Dc[:, self._TT]
        Cc = self._Cc = cross_rows(Dtc[:, _K1], Dtc[:, _K2])          # (3 xyz, 3 r, M)
        self._triple = dot_rows(Dtc[:, 0], Cc[:, 0])                  # D_0 . (D_1 x D_2)
        if self.bond:
            dz = Dtc[2]
            Hq = dz[:, None] * dz[None]
            self._Hqc = Hq + Hq * np.eye(3)[:, :, None]
            Hnz = np.zeros((3, 3, M))
            Hnz[_K1, _K2] = Cc[2]
            Hnz[_K2, _K1] = Cc[2]
            self._Hnzc = Hnz
        self._pattern = {}       # KKT sparsity patterns of this topology (see _kkt_solve)
        self._fused_at = None    # (s, A, Z or None, V, E_wall) of the last fused evaluation
        self._Hl_uniform = None  # contact-line Hessian blocks of a homogeneous wall
        self._rc = None          # triplet rows and columns of the Hessian

    def _amp(self, s):
        """Move amplitude of every vertex from the unknowns s."""
        return s if self._tie is None else s[self._tie]

    def positions(self, s):
        X = self.X0 + self._amp(s)[:, None] * self.D
        if self.groove is not None:   # contact line on the grooves z = f(y)
            X[self.line, 2] = self.groove.f(X[self.line, 1])
        return X

    def dirs(self, X):
        """Corner move directions D[T]; on grooves the contact-line ones follow f'(y)."""
        if self.groove is None:
            return self._Dt
        D = self.D.copy()
        D[self.line, 2] = self.groove.df(X[self.line, 1]) * D[self.line, 1]
        return D[self.T]

    def _line_integral(self, X, field, hessian=False):
        """Contact-line integral -loop W(y) dx (:func:`.wall.wall_terms`) of ``field`` at
        positions X: on grooves, the wetted substrate's share of the volume and of
        int z dV (:mod:`.substrates.grooves`)."""
        return wall_terms(X[self.line, :2], field, hessian)

    def _corners(self, X):
        return X[self.T[:, 0]], X[self.T[:, 1]], X[self.T[:, 2]]

    def volume_only(self, s):
        X = self.positions(s)
        V = total(VOLUME, X, self.T, self._corners(X))
        if self.groove is not None:
            V += self._line_integral(X, self.groove.volume)[0]
        return V

    def volume(self, s, grad=False):
        X = self.positions(s)
        V, gV, _ = in_moves(VOLUME, X, self.T, self.dirs(X), hessian=False)
        if self.groove is not None:
            Vs, gs_, _ = self._line_integral(X, self.groove.volume)
            V += Vs
        if grad:
            g = np.bincount(self._Tu.ravel(), weights=gV.ravel(), minlength=self.N)
            if self.groove is not None:
                g[self.line] += np.einsum("ik,ik->i", gs_, self.D[self.line, :2])
            return V, g
        return V

    def parts(self, s):
        """Dimensionless A_lv, A_sl (footprint), Z = int z dV, E_wall, V and E.

        At the point of the last fused evaluation (a converged Newton iterate) its terms
        are taken as they are (the same forms, summed in another order: round-off)."""
        last = self._fused_at
        if last is not None and np.array_equal(last[0], s):
            X = self.X0 + self._amp(s)[:, None] * self.D
            _, A, Z, V, Ew = last
            if Z is None:
                Z = float(total(GRAVITY, X, self.T))
            P = X[self.line, :2]
            Pj = np.concatenate((P[1:], P[:1]))
            Asl = 0.5 * np.sum(P[:, 0] * Pj[:, 1] - Pj[:, 0] * P[:, 1])
            return dict(A=float(A), Asl=Asl, Z=Z, Ew=Ew, V=float(V),
                        E=float(A) + self.bond * Z + Ew)
        X = self.positions(s)
        co = self._corners(X)
        A = float(total(AREA, X, self.T, co))
        Z = float(total(GRAVITY, X, self.T, co))
        V = float(total(VOLUME, X, self.T, co))
        P = X[self.line, :2]
        Ew = wall_energy(P, self.wall)
        Pj = np.concatenate((P[1:], P[:1]))          # np.roll(P, -1, axis=0)
        Asl = 0.5 * np.sum(P[:, 0] * Pj[:, 1] - Pj[:, 0] * P[:, 1])
        if self.groove is not None:
            V += self._line_integral(X, self.groove.volume)[0]
            Z += self._line_integral(X, self.groove.gravity)[0]
        return dict(A=A, Asl=Asl, Z=Z, Ew=Ew, V=V, E=A + self.bond * Z + Ew)

    def energy(self, s):
        """Dimensionless energy only (line search)."""
        X = self.positions(s)
        co = self._corners(X)
        E = total(AREA, X, self.T, co)
        if self.bond:
            E += self.bond * total(GRAVITY, X, self.T, co)
            if self.groove is not None:
                E += self.bond * self._line_integral(X, self.groove.gravity)[0]
        return E + wall_energy(X[self.line, :2], self.wall)

    def evaluate(self, s, p=0.0, hessian=True):
        """E, dE/ds, V, dV/ds and (optionally) the sparse Hessian of E - p V in s."""
        if self.groove is None:
            E, gs, V, gVs, hess = self._evaluate_fused(s)
            return E, gs, V, gVs, (hess(p) if hessian else None)
        return self._evaluate_kernels(s, p, hessian)

    def evaluate_lazy(self, s):
        """E, dE/ds, V, dV/ds and a function of p that returns the Hessian of E - p V at
        s, so a converged iterate never pays for a Hessian it does not need."""
        if self.groove is None:
            return self._evaluate_fused(s)
        E, gs, V, gVs, _ = self._evaluate_kernels(s, 0.0, False)
        return E, gs, V, gVs, lambda p: self._evaluate_kernels(s, p, True)[4]

    def _evaluate_fused(self, s):
        """:meth:`evaluate` for fixed move directions in one pass over the triangles: the
        area, volume and gravity forms of :mod:`.geometry` (AREA, VOLUME, GRAVITY) share
        the corner gathers and the (constant) direction cross products, and the Hessian is
        built only on request. The fast path of flat and striped substrates; a test checks
        it against :meth:`_evaluate_kernels`, the definitions, at round-off level.
        Coordinate-major: X is (3, N), the corner data (3 xyz, 3 corners, M)."""
        X = self._X0c + self._amp(s) * self._Dc
        XT = X[:, self._TT]                              # (xyz, corner, M)
        Dt = self._Dtc
        X1, X2 = XT[:, _K1], XT[:, _K2]                  # corners k + 1, k + 2
        e = X1 - X2                                      # e_k = X_{k+1} - X_{k+2}
        n = cross_rows(e[:, 1], e[:, 2])                   # (c - a) x (a - b) = (b - a) x (c - a)
        nn = np.sqrt(dot_rows(n, n))
        nh = n / nn
        JD = cross_rows(Dt, e)                             # dn/ds_k = d_k x e_k
        gA = 0.5 * dot_rows(nh[:, None], JD)               # (corner, M)
        A = E = 0.5 * nn.sum()
        cr = cross_rows(X1, X2)                            # X_{k+1} x X_{k+2}
        V = dot_rows(XT[:, 0], cr[:, 0]).sum() / 6.0
        gV = dot_rows(Dt, cr) / 6.0
        gt = gA
        bond = self.bond
        if bond:
            z = XT[2]
            yn = e[1]                                    # y_{k+1} - y_{k+2}
            xn = -e[0]                                   # x_{k+2} - x_{k+1}
            nz = dot_rows(XT[0], yn)
            S = z[0] + z[1] + z[2]
            q = 0.5 * (dot_rows(z, z) + S * S)
            Z = (nz * q).sum() / 24.0
            gnz = Dt[0] * yn + Dt[1] * xn
            gq = Dt[2] * (z + S)
            gZ = (gnz * q + nz * gq) / 24.0
            E = E + bond * Z
            gt = gt + bond * gZ
        P = np.ascontiguousarray(X[:2, self.line].T)
        Ew, gw, _ = wall_terms(P, self.wall, False)
        self._fused_at = (s.copy(), A, float(Z) if bond else None, V, Ew)
        E = E + Ew
        N = self.N
        gs = np.bincount(self._TTf, weights=gt.ravel(), minlength=N)
        gl = np.einsum("ik,ik->i", gw, self._Dline)
        if self._line_shared:
            np.add.at(gs, self._line_u, gl)
        else:
            gs[self._line_u] += gl
        gVs = np.bincount(self._TTf, weights=gV.ravel(), minlength=N)

        def hess(p):
            return self._hess_fused(P, p, XT, nn, nh, JD, gA,
                                    (q, nz, gnz, gq) if bond else None)
        return E, gs, V, gVs, hess

    def _hess_fused(self, P, p, XT, nn, nh, JD, gA, grav):
        """Hessian of E - p V from the intermediates of :meth:`_evaluate_fused` (built as
        (corner p, corner q, M) blocks, handed on in the (M, p, q) triplet layout)."""
        C = self._Cc
        J0, J1, J2 = JD[0], JD[1], JD[2]
        JJ = J0[:, None] * J0[None] + J1[:, None] * J1[None] + J2[:, None] * J2[None]
        HA = (JJ - gA[:, None] * gA[None] * 4.0) / nn
        # corner pair (p, q) = (r + 1, r + 2) of C_r = d_p x d_q, all three r at once
        t = dot_rows(nh[:, None], C)
        HA[_K1, _K2] += t
        HA[_K2, _K1] += t
        HV = np.zeros(HA.shape)
        t = dot_rows(XT, C) / 6.0
        HV[_K1, _K2] = t
        HV[_K2, _K1] = t
        Hs = 0.5 * HA - p * HV
        if self.bond:
            q, nz, gnz, gq = grav
            HZ = (q * self._Hnzc + nz * self._Hqc
                  + gnz[:, None] * gq[None] + gq[:, None] * gnz[None]) / 24.0
            Hs = Hs + self.bond * HZ
        Hl = self._Hl_uniform if self.wall.uniform is not None else None
        if Hl is None:
            Hl = self._line_blocks(wall_terms(P, self.wall, True)[2])
            if self.wall.uniform is not None:
                # a homogeneous wall's Hessian blocks do not depend on the positions, and the
                # move directions are fixed: the same blocks at every step
                self._Hl_uniform = Hl
        data = np.concatenate([Hs.transpose(2, 0, 1).ravel(), Hl.ravel()])
        return _Hess(self, data)

    def _line_blocks(self, Hw):
        """Per-edge (m, 2, 2) Hessian blocks in the line vertices' move coordinates from the
        (m, 4, 4) blocks of :func:`.wall.wall_terms` in (x_i, y_i, x_j, y_j)."""
        return np.einsum("eak,eakbl,ebl->eab", self._Dl, Hw.reshape(-1, 2, 2, 2, 2), self._Dl)

    def _evaluate_kernels(self, s, p=0.0, hessian=True):
        """:meth:`evaluate` from the term definitions (:mod:`.geometry` for the triangles,
        :func:`.wall.wall_terms` for the contact line): any substrate, grooves included.

        E = AREA + bond GRAVITY + wall, constraint VOLUME; on grooves the contact line
        adds the footprint's volume and gravity line integrals and rides on z = f(y)."""
        X = self.positions(s)
        Dt = self.dirs(X)
        co = self._corners(X)
        A, gA, HA = in_moves(AREA, X, self.T, Dt, hessian, co)
        V, gV, HV = in_moves(VOLUME, X, self.T, Dt, hessian, co)
        E, gt = A, gA
        if self.bond:
            Z, gZ, HZ = in_moves(GRAVITY, X, self.T, Dt, hessian, co)
            E = E + self.bond * Z
            gt = gt + self.bond * gZ
        Ew, gw, Hw = wall_terms(X[self.line, :2], self.wall, hessian)
        E = E + Ew
        if self.groove is not None:
            Vs, gVl, HVl = self._line_integral(X, self.groove.volume, hessian)
            V = V + Vs
            if self.bond:
                Zs, gZl, HZl = self._line_integral(X, self.groove.gravity, hessian)
                E = E + self.bond * Zs
                gw = gw + self.bond * gZl
                if hessian:
                    Hw = Hw + self.bond * HZl
        Tf = self._Tu.ravel()
        gs = np.bincount(Tf, weights=gt.ravel(), minlength=self.N)
        gs[self.line] += np.einsum("ik,ik->i", gw, self.D[self.line, :2])
        gVs = np.bincount(Tf, weights=gV.ravel(), minlength=self.N)
        if self.groove is not None:
            gVs[self.line] += np.einsum("ik,ik->i", gVl, self.D[self.line, :2])
        if not hessian:
            return E, gs, V, gVs, None
        Hs = HA - p * HV
        if self.bond:
            Hs = Hs + self.bond * HZ
        if self.groove is not None:
            Hw = Hw - p * HVl
        data = np.concatenate([Hs.ravel(), self._line_blocks(Hw).ravel()])
        H = _Hess(self, data)
        if self.groove is not None:
            # second derivative of the line vertices' z = f(y(s)): g_z f''(y) d_y^2
            Tb = self._band
            gz = axis_gradient(AREA, X, Tb, 2)[self.line]
            gz = gz - p * axis_gradient(VOLUME, X, Tb, 2)[self.line]
            if self.bond:
                gz = gz + self.bond * axis_gradient(GRAVITY, X, Tb, 2)[self.line]
            dy = self.D[self.line, 1]
            H.add_diagonal(self.line, gz * self.groove.d2f(X[self.line, 1]) * dy * dy)
        return E, gs, V, gVs, H

    def project_volume(self, s, maxit=30, gV=None):
        """Move along dV/ds until V = V0 to round-off; returns the new s.

        With fixed move directions (no grooves) V(s + beta d) is a cubic in beta (each
        triangle's volume is trilinear in its corners): its four coefficients cost one pass
        over the triangles and its root is found by scalar Newton (:meth:`_project_cubic`).
        On grooves, or if that root search fails, :meth:`_project_secant`.
        """
        if self.groove is None:
            out = self._project_cubic(s, gV)
            if out is not None:
                return out
        return self._project_secant(s, maxit, gV)

    def _project_cubic(self, s, gV=None):
        """Root of the cubic 6 V(beta) = c0 + c1 beta + c2 beta^2 + c3 beta^3 along
        d = gV / |gV|^2 (gV at s, or the one passed in), or None if scalar Newton from
        beta = 0 does not settle. Per triangle, with A_k the corners at s and
        d_k D_k their moves (C_k = D_{k+1} x D_{k+2}), c0 = A_0 . (A_1 x A_2),
        c1 = sum_k d_k D_k . (A_{k+1} x A_{k+2}), c2 = sum_k d_{k+1} d_{k+2} A_k . C_k,
        c3 = d_0 d_1 d_2 D_0 . C_0. Corner by corner ((3, M) coordinate-major arrays, as in
        :meth:`_evaluate_fused`): the three corner cross products cost what one volume
        evaluation's gathers and cross product do."""
        X = self._X0c + self._amp(s) * self._Dc
        XT = X[:, self._TT]
        A0, A1, A2 = XT[:, 0], XT[:, 1], XT[:, 2]
        c12, c20, c01 = cross_rows(A1, A2), cross_rows(A2, A0), cross_rows(A0, A1)
        Dt, C = self._Dtc, self._Cc
        g0, g1, g2 = dot_rows(Dt[:, 0], c12), dot_rows(Dt[:, 1], c20), dot_rows(Dt[:, 2], c01)
        T0, T1, T2 = self._TTu
        if gV is None:
            gV = (np.bincount(T0, weights=g0, minlength=self.N)
                  + np.bincount(T1, weights=g1, minlength=self.N)
                  + np.bincount(T2, weights=g2, minlength=self.N)) / 6.0
        d = gV / _vdot(gV, gV)
        d0, d1, d2 = d[self._TTu]
        # sums by einsum, not BLAS dot: OpenBLAS threads its ddot above ~10^4 entries, and
        # on a busy machine the thread hand-off cost ~14 ms per product (measured, M = 60k)
        ein = np.einsum
        c0 = ein("m,m->", A0[0], c12[0]) + ein("m,m->", A0[1], c12[1]) \
            + ein("m,m->", A0[2], c12[2])
        c1 = ein("m,m->", d0, g0) + ein("m,m->", d1, g1) + ein("m,m->", d2, g2)
        c2 = ein("m,m->", d1 * d2, dot_rows(A0, C[:, 0])) \
            + ein("m,m->", d2 * d0, dot_rows(A1, C[:, 1])) \
            + ein("m,m->", d0 * d1, dot_rows(A2, C[:, 2]))
        c3 = ein("m,m->", d0 * d1 * d2, self._triple)
        f0 = c0 - 6.0 * self.V0
        tol = 6.0 * _VTOL * 1e-2 * self.V0     # the cubic's own round-off, far below _VTOL
        b = 0.0
        for _ in range(30):
            f = f0 + b * (c1 + b * (c2 + b * c3))
            if abs(f) <= tol:
                return s + b * d
            df = c1 + b * (2.0 * c2 + 3.0 * b * c3)
            if not (math.isfinite(f) and math.isfinite(df)) or df == 0.0:
                return None
            b -= f / df
        return None

    def _project_secant(self, s, maxit=30, gV=None):
        """:meth:`project_volume` by secant iterations on measured volumes.

        Secant iterations on beta in V(s + beta d) = V0 with d = gV / |gV|^2 (gV at s, or
        the one passed in): after a KKT step the volume is already right to first order,
        so one or two volume-only evaluations reach round-off.

        Round-off level is ``_VTOL`` relative: the volume is a sum over M triangles,
        whose rounding error grows like sqrt(M) ulp (measured up to 1.1e-15 over the solves of rings 4, 8, 16, meshes of up to 6144 triangles),
        so a target at 1e-15 was met only by chance and cost up to 8 extra evaluations.
        """
        s = s.copy()
        if gV is None:
            _, gV = self.volume(s, grad=True)
        d = gV / _vdot(gV, gV)
        V = self.volume_only(s)
        b0, V0b = 0.0, V
        b1 = self.V0 - V           # first guess: dV/dbeta = 1 at beta = 0
        vtol = _VTOL * self.V0
        for _ in range(8):   # superlinear: a 5 % start error (a coarse cap) needs about 6
            if abs(V0b - self.V0) <= vtol:
                return s + b0 * d
            V1 = self.volume_only(s + b1 * d)
            slope = (V1 - V0b) / (b1 - b0) if b1 != b0 else 0.0
            b0, V0b = b1, V1
            if not np.isfinite(slope) or abs(slope) < 1e-3:
                break
            b1 = b1 + (self.V0 - V1) / slope
        if abs(V0b - self.V0) <= vtol:
            return s + b0 * d
        # fallback: Newton along the current volume gradient
        s = s + b0 * d
        for _ in range(maxit):
            V, g = self.volume(s, grad=True)
            if abs(V - self.V0) <= vtol:
                return s
            s = s + (self.V0 - V) / _vdot(g, g) * g
        V = self.volume_only(s)
        if not abs(V - self.V0) <= 1e-12 * self.V0:
            raise ConvergenceError("volume projection failed", maxit, abs(V - self.V0) / self.V0,
                                   {"s": s})
        return s


class _Hess:
    """Sparse Hessian kept as COO triplets, so the bordered KKT matrix is built in one go."""

    def __init__(self, prob, data):
        self.N = prob.N
        self.prob = prob
        if prob._rc is None:
            prob._rc = (np.concatenate([prob._rows, prob._lrows]),
                        np.concatenate([prob._cols, prob._lcols]))
        self.rows, self.cols = prob._rc
        self.data = data
        self.shape = (self.N, self.N)

    def add_diagonal(self, idx, vals):
        self.rows = np.concatenate([self.rows, idx])
        self.cols = np.concatenate([self.cols, idx])
        self.data = np.concatenate([self.data, vals])

    def diagonal(self):
        on = self.rows == self.cols
        return np.bincount(self.rows[on], weights=self.data[on], minlength=self.N)

    def toarray(self):
        from scipy.sparse import coo_matrix

        return coo_matrix((self.data, (self.rows, self.cols)), shape=self.shape).toarray()


# KKT patterns shared across problems of one topology, keyed by the triplet layout itself
# (its bytes: equal keys mean equal arrays, so no collision can pick a wrong pattern)
_PATTERN: dict = {}


def _cached(prob, key, H):
    """The entry cached on ``prob`` under ``key`` for H's triplet layout, or None. A
    problem sees at most two layouts (with and without the grooves' line diagonal); the
    stored rows and columns are compared in full, by identity first."""
    hit = prob._pattern.get(key)
    if hit is None:
        return None
    rows, cols, value = hit
    same = (rows is H.rows or np.array_equal(rows, H.rows)) and \
        (cols is H.cols or np.array_equal(cols, H.cols))
    return value if same else None


def _kkt_pattern(H):
    """CSC pattern of the bordered KKT matrix of H's triplet layout,
    cached on the problem (one topology) and, keyed by the layout, across problems."""
    prob, n = H.prob, H.N
    pat = _cached(prob, len(H.rows), H)
    if pat is not None:
        return pat
    key = (n, H.rows.dtype.str, H.rows.tobytes(), H.cols.dtype.str, H.cols.tobytes())
    pat = _PATTERN.get(key)
    if pat is None:
        idx = np.arange(n)
        rows = np.concatenate([H.rows, idx, np.full(n, n), idx])
        cols = np.concatenate([H.cols, np.full(n, n), idx, idx])
        lin = cols.astype(np.int64) * (n + 1) + rows
        # np.unique(lin, return_inverse=True) by a stable sort (timsort runs on the
        # triangle-ordered layout: 1.5-1.8x faster at 26k-102k triplets, same arrays)
        order = np.argsort(lin, kind="stable")
        srt = lin[order]
        new = np.empty(len(srt), bool)
        new[:1] = True
        np.not_equal(srt[1:], srt[:-1], out=new[1:])
        uniq = srt[new]
        inv = np.empty(len(lin), np.int64)
        inv[order] = np.cumsum(new) - 1
        colu, rowu = np.divmod(uniq, n + 1)
        indices = rowu.astype(np.int32)
        indptr = np.zeros(n + 2, np.int32)
        np.cumsum(np.bincount(colu, minlength=n + 1), out=indptr[1:])
        pat = _KKTPattern(inv, len(uniq), indices, indptr)
        if len(_PATTERN) > 32:
            _PATTERN.clear()
        _PATTERN[key] = pat
    prob._pattern[len(H.rows)] = (H.rows, H.cols, pat)
    return pat


def _kkt_solve(H, g, shift=0.0):
    """Factors of the bordered KKT matrix [[H + shift I, g], [g^T, 0]] (an object with
    ``solve``) and n.

    The matrix is symmetric: its upper triangle is factorised as L D L^T by QDLDL (AMD
    order, computed once per sparsity pattern and thread, then numeric refactorisations
    only). QDLDL does not pivot, so a zero pivot (RuntimeError) falls back to a pivoted
    LU of the same matrix (dense LAPACK below _DENSE_N unknowns, else SuperLU); the
    fallback raises RuntimeError only if the matrix is singular.
    """
    n = H.N
    pat = _kkt_pattern(H)
    vals = np.concatenate([H.data, g, g, np.full(n, shift)])
    if _USE_LDL:
        try:
            return _ldl(pat, vals), n
        except RuntimeError:
            pass
    if n < _DENSE_N:
        return _kkt_dense(H, g, shift), n
    from scipy.sparse import csc_matrix
    from scipy.sparse.linalg import splu

    data = np.bincount(pat.inv, weights=vals, minlength=pat.nnz)
    K = csc_matrix((data, pat.indices, pat.indptr), shape=(n + 1, n + 1))
    return splu(K, **_SPLU_OPTS), n


# QDLDL solvers (with their matrices) per KKT pattern and thread: the AMD order and the
# symbolic factorisation of a topology are computed once per process
_LDL: dict = {}


def _ldl(pat, vals):
    """QDLDL factors of the KKT matrix whose triplet values are ``vals``, refactorised in
    place in the solver kept for this pattern and thread (a minimiser only ever uses its
    latest factorisation, and one thread runs one minimiser at a time)."""
    up = pat.upper()
    data = np.bincount(up.inv, weights=vals[up.take], minlength=up.nnz)
    key = (id(pat), threading.get_ident())
    hit = _LDL.get(key)
    if hit is None or hit[0] is not pat:
        import qdldl
        from scipy.sparse import csc_matrix

        K = csc_matrix((data, up.indices, up.indptr), shape=(pat.size, pat.size))
        _LDL.pop(key, None)
        f = qdldl.Solver(K, upper=True)
        if len(_LDL) > 64:
            _LDL.clear()
        _LDL[key] = (pat, K, f)
        return f
    _, K, f = hit
    K.data[:] = data
    try:
        f.update(K, upper=True)
    except RuntimeError:
        del _LDL[key]
        raise
    return f


class _KKTPattern:
    """CSC pattern of one KKT triplet layout: ``inv`` sums the triplet values into the
    ``nnz`` entries of (``indices``, ``indptr``), a ``size`` x ``size`` matrix;
    :meth:`upper` is the same for its upper triangle (what QDLDL reads)."""

    __slots__ = ("inv", "nnz", "indices", "indptr", "size", "_upper", "take")

    def __init__(self, inv, nnz, indices, indptr):
        self.inv, self.nnz, self.indices, self.indptr = inv, nnz, indices, indptr
        self.size = len(indptr) - 1
        self._upper = self.take = None

    def upper(self):
        """The pattern of the upper triangle; its ``take`` lists the triplets it sums (the
        others are the mirrored lower ones)."""
        if self._upper is None:
            cols = np.repeat(np.arange(self.size), np.diff(self.indptr))
            keep = self.indices <= cols
            emap = np.cumsum(keep) - 1
            take = np.flatnonzero(keep[self.inv])
            indptr = np.zeros(self.size + 1, np.int32)
            np.cumsum(np.bincount(cols[keep], minlength=self.size), out=indptr[1:])
            up = _KKTPattern(emap[self.inv[take]], int(keep.sum()),
                             self.indices[keep], indptr)
            up.take = take
            self._upper = up
        return self._upper


# Below this many unknowns the KKT matrix is factorised dense (LAPACK getrf): measured
# 0.008 vs 0.041 ms at N = 19, 0.024 vs 0.071 ms at N = 61, 0.35 vs 0.27 ms at N = 217.
_DENSE_N = 160


class _DenseLU:
    """Dense LU factors (LAPACK getrf, partial pivoting) with the ``solve`` of scipy's
    SuperLU object. LAPACK is called directly: scipy.linalg.lu_factor / lu_solve compute the
    same factors but their argument handling cost about as much as the factorisation itself
    below a hundred unknowns."""

    def __init__(self, K):
        from scipy.linalg.lapack import dgetrf

        lu, self._piv, info = dgetrf(K, overwrite_a=1)
        if info < 0 or not np.all(np.isfinite(lu)) or np.any(np.diag(lu) == 0.0):
            raise RuntimeError("Factor is exactly singular")
        self._lu = lu

    def solve(self, b):
        from scipy.linalg.lapack import dgetrs

        return dgetrs(self._lu, self._piv, b)[0]


def _kkt_dense(H, g, shift):
    """Dense [[H + shift I, g], [g^T, 0]], its flat scatter index cached per topology."""
    n = H.N
    key = ("dense", len(H.rows))
    lin = _cached(H.prob, key, H)
    if lin is None:
        idx = np.arange(n)
        rows = np.concatenate([H.rows, idx, np.full(n, n), idx])
        cols = np.concatenate([H.cols, np.full(n, n), idx, idx])
        # column-major (LAPACK's order): the transpose of the reshaped sum is K, no copy
        lin = cols.astype(np.int64) * (n + 1) + rows
        H.prob._pattern[key] = (H.rows, H.cols, lin)
    vals = np.concatenate([H.data, g, g, np.full(n, shift)])
    K = np.bincount(lin, weights=vals, minlength=(n + 1) ** 2).reshape(n + 1, n + 1).T
    return _DenseLU(K)


# The pivoted fallback: COLAMD without supernode relaxation / panels (1.3-1.5x faster than
# SuperLU's defaults on these KKT matrices, N = 217 .. 12481)
_SPLU_OPTS = dict(permc_spec="COLAMD", relax=1, panel_size=1)
# L D L^T by QDLDL first (False: the pivoted LU only, for cross-checks). Its numeric
# refactorisation against SuperLU's on the flat drop's KKT matrices: 0.23 vs 1.8 ms at
# N = 818, 0.61 vs 8.9 ms at 1802, 6.0 vs 23 ms at 7058, 66 vs 258 ms at 35318
# (the dense LU below 160 unknowns: 0.01 vs 0.04 ms at N = 62); no BLAS, so its rounding is
# the same on every CPU
_USE_LDL = True


def newton_gtol(tol: float | None) -> float:
    """Newton's stopping gradient [-] for a solve to ``tol`` [-] (every substrate model):
    1e-3 tol, within 1e-10 (also without a tol) and 1e-6.

    Measured against fully converged levels (gtol 1e-12; flat 30 deg Bo 5, 60 deg, 120 deg
    Bo 1 and the striped benchmark scene at 8 and 16 rings): the outputs differ by at most
    1.2e-7 relative at gtol 1e-6 (1.3e-6 at 1e-5) and the error estimate by 1.2e-3 of
    itself, far below the tol asked. Newton then skips its last step, which only squared an
    already negligible residual. In the effective groove model (the grooved methanol-water
    main job, 14 compositions at tol 1e-2, gtol 1e-6 against 1e-10) the outputs moved by at
    most 2.7e-8 relative and the estimates by 6e-6 of themselves, with the same band edges
    and regimes, and Newton's time per drop fell by 10-20 %. On explicit grooves (the three
    held-out sets of benchmarks/calibrate_mesh_estimate.py, 45 tol-path answers at 1e-2 to
    3e-4) the levels stayed the same, the estimates moved by at most 6e-4 of themselves and
    the true errors by at most 3e-8, and a 125 deg drop whose 104-ring level stalled at
    5.2e-10 under gtol 1e-10 now solves.

    Examples
    --------
    >>> newton_gtol(1e-3), newton_gtol(1e-5), newton_gtol(None), newton_gtol(1e-9)
    (1e-06, 1e-08, 1e-10, 1e-10)
    """
    if tol is None:
        return 1e-10
    return min(1e-6, max(1e-10, 1e-3 * float(tol)))


def minimise(prob: DropProblem, s0=None, *, gtol=1e-10, maxiter=60, state=None,
             early_chord=False):
    """Minimise E at V = V0; returns (s, p, info).

    ``early_chord``: reuse the last factorisation as soon as an iterate's residual is below
    1e-3 (smooth energies: flat and striped walls; one factorisation fewer per level,
    measured 20-30 % off tol 1e-5 on the flat benchmark drop) instead of after two such
    iterates, or after one reached by a Newton step that cut the residual 100-fold (the
    default, kept where lines pin at groove edges: the early chord stalled an explicit
    Cassie drop on rectangular ridges at residual 1e-5; the 100-fold cut, Newton's
    quadratic range, saves the third factorisation of the grooved main job's 80-ring band
    levels, 2.9e-1 -> 1.2e-3 -> 5.6e-7).

    Raises
    ------
    ConvergenceError
        If the projected gradient does not reach ``gtol`` (relative) within ``maxiter``
        Newton iterations; its ``state`` holds the last iterate and residual history.
    """
    try:
        s = prob.project_volume(np.zeros(prob.N) if s0 is None else np.asarray(s0, float))
    except ConvergenceError as e:
        raise ConvergenceError("initial volume projection failed", e.iterations, e.residual,
                               dict(state or {}, **e.state)) from None
    ev = prob.evaluate_lazy(s)      # reused by the first iteration (same s)
    E, g, V, gV, _ = ev
    p = _vdot(g, gV) / _vdot(gV, gV)
    history = []
    fallbacks = 0
    nfact = 0
    lu = None          # last factorisation, reused for chord steps near the minimum
    big = prob.N >= _DENSE_N
    chord_ok = False
    for it in range(1, maxiter + 1):
        E, g, V, gV, hess = ev   # at s: from before the loop, or the accepted trial point
        p_ls = _vdot(g, gV) / _vdot(gV, gV)
        r = g - p_ls * gV
        res = _norm(r) / max(_norm(g), 1e-300)
        ok_before = chord_ok
        if history and chord_ok and res > 0.1 * history[-1]:
            chord_ok = False   # the last step did not contract: refactorise from now on
        history.append(res)
        if not np.isfinite(res):
            break
        if res <= gtol:
            return s, p_ls, dict(iterations=it - 1, residual=res, history=history,
                                 fallbacks=fallbacks, factorisations=nfact)
        # chord steps only where a factorisation is dear (a dense one costs less than the
        # extra iteration of the chord's linear convergence): with early_chord once this
        # iterate's residual is below 1e-3, else once the previous one's was, or once this
        # one's is after a Newton step that cut it 100-fold
        if early_chord:
            chord = chord_ok and lu is not None and res < 1e-3 and big
        else:
            chord = (ok_before and lu is not None and len(history) > 1
                     and (history[-2] < 1e-3 or (res < 1e-3 and res < 1e-2 * history[-2]))
                     and big)
        H = None if chord else hess(p)
        rhs = np.concatenate([-(g - p * gV), [prob.V0 - V]])
        step = None
        if chord:
            sol = lu.solve(rhs)
            if np.all(np.isfinite(sol)) and _vdot(r, sol[:-1]) < 0:
                step = (sol[:-1], p - sol[-1])
            else:
                chord_ok = False
                H = hess(p)
        if step is None:
            for shift in (0.0, 1e-6, 1e-3, 1e-1):
                try:
                    nfact += 1
                    lu, n = _kkt_solve(H, gV, shift * np.abs(H.diagonal()).max() if shift else 0.0)
                except RuntimeError:  # singular factor
                    continue
                sol = lu.solve(rhs)
                ds, p_new = sol[:n], p - sol[n]
                if not np.all(np.isfinite(sol)):
                    continue
                # a slope at the energy's round-off counts as descent: next to a minimum
                # with a near-null mode (a drop sliding along grooves) the Newton step is
                # mostly along that mode and r @ ds has a random sign at ~1e-14 |E|
                # (measured: rejecting it stalled Newton at residual 1e-9, taking it
                # reached 6e-15 in two steps)
                if _vdot(r, ds) < 1e-13 * abs(E) or _norm(ds) < 1e-14 * (1 + _norm(s)):
                    step = (ds, p_new)
                    chord_ok = shift == 0.0
                    break
        if step is None:  # projected gradient fallback
            fallbacks += 1
            lu, chord_ok = None, False
            ds = -r / max(np.abs(H.diagonal()).max(), 1e-300)
            p_new = p_ls
        else:
            ds, p_new = step
        # backtracking line search on the volume manifold
        # (the full step is tried with the full evaluation the next iteration needs anyway,
        # the shortened ones with the energy alone)
        alpha = 1.0
        accepted = False
        slope = _vdot(r, ds)
        ev_t = None
        for _ in range(30):
            try:
                st = prob.project_volume(s + alpha * ds, gV=gV)
            except ConvergenceError:
                alpha *= 0.5
                continue
            if alpha == 1.0:
                ev_t = prob.evaluate_lazy(st)
                Et = ev_t[0]
            else:
                Et = prob.energy(st)
            if np.isfinite(Et) and (Et <= E + 1e-4 * alpha * slope
                                    or abs(Et - E) <= 1e-13 * abs(E)):
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            break
        s, p = st, (p_new if alpha == 1.0 else p_ls)
        ev = ev_t if alpha == 1.0 else prob.evaluate_lazy(s)
    raise ConvergenceError("mesh minimiser did not converge", len(history),
                           history[-1] if history else float("nan"),
                           dict(state or {}, s=s, pressure=p, history=history))
