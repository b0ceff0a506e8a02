"""The triangle energy terms of a drop surface, each defined once: value, gradient, Hessian.

``X`` is an (N, 3) vertex array [length], ``T`` an (M, 3) integer array of
outward-oriented triangles with corners a, b, c. The surface together with the wetted
footprint on z = 0 bounds the drop; with the origin in that plane the footprint adds
nothing to the flux integrals, so per triangle:

* area     A = |n| / 2, with n = (b - a) x (c - a);
* volume   V = a . (b x c) / 6                     (divergence theorem, field x/3);
* gravity  Z = int z dV = n_z q / 24               (field (0, 0, z^2/2)), with
  q = sum z_i^2 + sum_{i<j} z_i z_j; exact for linear triangles.

Each term is written as forms over the triangles, as a finite-element code writes its
weak forms once and assembles them (scikit-fem's ``docs/examples/ex10.py`` does this for
the minimal-surface energy): :meth:`~Term.local` gathers the per-triangle state at the
current positions, :meth:`~Term.along` the first-derivative pieces along one move
direction per corner (an (M, 3, 3) array U: corner k of triangle m moves along U[m, k]),
and then

* ``value(loc)``: the total [length^d];
* ``grad(loc, u)``: the linear form, (M, 3) dE/ds_k for corner moves X_k + s_k U_k;
* ``hess(loc, u, v)``: the bilinear form, (M, 3, 3) U_p^T (d^2E / dX_p dX_q) V_q.

Two assemblies use them: :func:`in_moves` (one direction per vertex, X = X0 + s D: the
minimiser's coordinates, 3x3 blocks) and :func:`in_xyz` (the three axes at every vertex:
the (N, 3) gradient and (M, 9, 9) Hessian blocks ordered (a xyz, b xyz, c xyz)). The
contact-line terms (the wall energy, and on grooves the footprint's volume and gravity) are
line integrals, defined once in :func:`.wall.wall_terms`. The minimiser's fast path
(:meth:`.newton.DropProblem._evaluate_fused`) fuses these terms for fixed directions; a
test checks it against these definitions at round-off level.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

__all__ = ["Term", "AREA", "VOLUME", "GRAVITY", "total", "in_moves", "in_xyz", "axis_gradient",
           "area_terms", "volume_terms", "gravity_terms", "area_s", "volume_s", "gravity_s",
           "cross", "cross_rows", "dot_rows"]


def cross(u, v):
    """u x v over the last axis (np.cross without its axis bookkeeping, which dominates
    for the small arrays of a mesh solve)."""
    u0, u1, u2 = u[..., 0], u[..., 1], u[..., 2]
    v0, v1, v2 = v[..., 0], v[..., 1], v[..., 2]
    out = np.empty(u.shape if u.shape == v.shape else np.broadcast_shapes(u.shape, v.shape))
    out[..., 0] = u1 * v2 - u2 * v1
    out[..., 1] = u2 * v0 - u0 * v2
    out[..., 2] = u0 * v1 - u1 * v0
    return out


def cross_rows(u, v):
    """u x v over the first axis: coordinate-major (3, ...) arrays, whose components are
    contiguous rows (the Newton kernels' and the edge flips' layout)."""
    # np.broadcast_shapes costs ~10 us a call, a third of the whole product on small meshes
    out = np.empty(u.shape if u.shape == v.shape else np.broadcast_shapes(u.shape, v.shape))
    out[0] = u[1] * v[2] - u[2] * v[1]
    out[1] = u[2] * v[0] - u[0] * v[2]
    out[2] = u[0] * v[1] - u[1] * v[0]
    return out


def dot_rows(u, v):
    """u . v over the first axis of coordinate-major (3, ...) arrays."""
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _dot(u, v):
    return np.einsum("...k,...k->...", u, v)


def _corners(X, T):
    return X[T[:, 0]], X[T[:, 1]], X[T[:, 2]]


# corner pairs (p, q = p + 1) and the third corner r = p + 2, cyclically
_PAIRS = ((0, 1, 2), (1, 2, 0), (2, 0, 1))


class Term:
    """One triangle energy term (see the module text for the forms)."""

    name = ""

    def local(self, co, first: bool = True):
        """Per-triangle state at the corner positions ``co = (a, b, c)``; with
        ``first=False`` only what :meth:`value` needs."""
        raise NotImplementedError

    def value(self, loc) -> float:
        raise NotImplementedError

    def along(self, loc, U):
        """First-derivative pieces along the corner directions U (M, 3, 3)."""
        raise NotImplementedError

    def grad(self, loc, u) -> np.ndarray:
        raise NotImplementedError

    def hess(self, loc, u, v) -> np.ndarray:
        raise NotImplementedError


class _Area(Term):
    """A = |n| / 2. Along corner directions U, with e_k = X_{k+1} - X_{k+2}:
    dn/ds_k = U_k x e_k, dA/ds_k = n^ . (U_k x e_k) / 2, and

        d^2A/ds_p ds_q = [J_p . J_q - (n^ . J_p)(n^ . J_q)] / (2 |n|) + n^ . d^2n / 2,

    with J_k = U_k x e_k and d^2n = U_p x V_q for q = p + 1 (V_p x U_q for q = p - 1)."""

    name = "area"

    def local(self, co, first=True):
        a, b, c = co
        n = cross(b - a, c - a)
        nn = np.sqrt(_dot(n, n))
        if not first:
            return SimpleNamespace(nn=nn)
        return SimpleNamespace(nn=nn, nh=n / nn[:, None], e=np.stack([b - c, c - a, a - b], 1))

    def value(self, loc):
        return 0.5 * loc.nn.sum()

    def along(self, loc, U):
        J = cross(U, loc.e)
        return SimpleNamespace(U=U, J=J, g=0.5 * _dot(loc.nh[:, None, :], J))

    def grad(self, loc, u):
        return u.g

    def hess(self, loc, u, v):
        H = (np.einsum("mak,mbk->mab", u.J, v.J) - u.g[:, :, None] * v.g[:, None, :] * 4.0) \
            / loc.nn[:, None, None]
        same = v is u
        for p, q, _ in _PAIRS:
            t = _dot(loc.nh, cross(u.U[:, p], v.U[:, q]))
            H[:, p, q] += t
            H[:, q, p] += t if same else _dot(loc.nh, cross(v.U[:, p], u.U[:, q]))
        return 0.5 * H


class _Volume(Term):
    """V = a . (b x c) / 6. dV/ds_k = U_k . (X_{k+1} x X_{k+2}) / 6, and
    d^2V/ds_p ds_q = X_r . (U_p x V_q) / 6 for q = p + 1 (r the third corner), zero on the
    diagonal."""

    name = "volume"

    def local(self, co, first=True):
        a, b, c = co
        return SimpleNamespace(co=co, bc=cross(b, c))

    def value(self, loc):
        return np.einsum("mk,mk->", loc.co[0], loc.bc) / 6.0

    def along(self, loc, U):
        a, b, c = loc.co
        cr = getattr(loc, "cr", None)
        if cr is None:
            cr = loc.cr = np.stack([loc.bc, cross(c, a), cross(a, b)], 1)
        return SimpleNamespace(U=U, g=_dot(U, cr) / 6.0)

    def grad(self, loc, u):
        return u.g

    def hess(self, loc, u, v):
        H = np.zeros(u.g.shape + (3,))
        same = v is u
        for p, q, r in _PAIRS:
            t = _dot(loc.co[r], cross(u.U[:, p], v.U[:, q])) / 6.0
            H[:, p, q] = t
            H[:, q, p] = t if same else _dot(loc.co[r], cross(v.U[:, p], u.U[:, q])) / 6.0
        return H


class _Gravity(Term):
    """Z = n_z q / 24 with n_z = sum_k x_k (y_{k+1} - y_{k+2}) and
    q = (sum z_i^2 + (sum z_i)^2) / 2. Along U: dn_z/ds_k = U_kx (y_{k+1} - y_{k+2}) +
    U_ky (x_{k+2} - x_{k+1}), dq/ds_k = U_kz (z_k + sum z), and

        d^2Z = [q d^2n_z + n_z d^2q + dn_z(U) dq(V) + dq(U) dn_z(V)] / 24,

    with d^2q/ds_p ds_q = U_pz V_qz (1 + delta_pq) and d^2n_z = U_px V_qy - U_py V_qx for
    q = p + 1 (V_px U_qy - V_py U_qx for q = p - 1)."""

    name = "gravity"

    def local(self, co, first=True):
        a, b, c = co
        xa, xb, xc = a[:, 0], b[:, 0], c[:, 0]
        ya, yb, yc = a[:, 1], b[:, 1], c[:, 1]
        y1, y2, y0 = yb - yc, yc - ya, ya - yb            # y_{k+1} - y_{k+2}, k = a, b, c
        nz = xa * y1 + xb * y2 + xc * y0
        z = np.stack([a[:, 2], b[:, 2], c[:, 2]], 1)
        S = z.sum(1)
        q = 0.5 * (_dot(z, z) + S * S)
        if not first:
            return SimpleNamespace(nz=nz, q=q)
        yn = np.stack([y1, y2, y0], 1)
        xn = np.stack([xc - xb, xa - xc, xb - xa], 1)   # x_{k+2} - x_{k+1}
        return SimpleNamespace(z=z, yn=yn, xn=xn, S=S, nz=nz, q=q)

    def value(self, loc):
        return (loc.nz * loc.q).sum() / 24.0

    def along(self, loc, U):
        gnz = U[..., 0] * loc.yn + U[..., 1] * loc.xn
        gq = U[..., 2] * (loc.z + loc.S[:, None])
        return SimpleNamespace(U=U, gnz=gnz, gq=gq)

    def grad(self, loc, u):
        return (u.gnz * loc.q[:, None] + loc.nz[:, None] * u.gq) / 24.0

    def hess(self, loc, u, v):
        U, V = u.U, v.U
        Hq = U[..., 2][:, :, None] * V[..., 2][:, None, :]
        Hq = Hq + Hq * np.eye(3)[None]
        Hnz = np.zeros(Hq.shape)
        same = v is u
        for p, q_, _ in _PAIRS:
            cz = U[:, p, 0] * V[:, q_, 1] - U[:, p, 1] * V[:, q_, 0]
            Hnz[:, p, q_] = cz
            Hnz[:, q_, p] = cz if same else V[:, p, 0] * U[:, q_, 1] - V[:, p, 1] * U[:, q_, 0]
        return (loc.q[:, None, None] * Hnz + loc.nz[:, None, None] * Hq
                + u.gnz[:, :, None] * v.gq[:, None, :] + u.gq[:, :, None] * v.gnz[:, None, :]) / 24.0


AREA, VOLUME, GRAVITY = _Area(), _Volume(), _Gravity()


def total(term: Term, X, T, corners=None) -> float:
    """Total of ``term`` over the triangles [length^2, ^3 or ^4]."""
    co = _corners(X, T) if corners is None else corners
    return term.value(term.local(co, first=False))


def in_moves(term: Term, X, T, Dt, hessian=True, corners=None):
    """Value, per-triangle gradient (M, 3) and Hessian (M, 3, 3) of ``term`` for moves of
    the corners along ``Dt`` (the (M, 3, 3) array ``D[T]`` of the vertex directions)."""
    co = _corners(X, T) if corners is None else corners
    loc = term.local(co)
    u = term.along(loc, Dt)
    return term.value(loc), term.grad(loc, u), (term.hess(loc, u, u) if hessian else None)


def _axes(M):
    return [np.broadcast_to(np.eye(3)[i], (M, 3, 3)) for i in range(3)]


def _scatter(N, T, g_t):
    """Sum per-triangle vertex gradients (M, 3, 3) into an (N, 3) array."""
    g = np.zeros((N, 3))
    for k in range(3):  # three corners, not a loop over elements
        np.add.at(g, T[:, k], g_t[:, k])
    return g


def in_xyz(term: Term, X, T, hessian=True):
    """Value, (N, 3) gradient and (M, 9, 9) Hessian blocks of ``term`` in the vertex
    coordinates, blocks ordered (a xyz, b xyz, c xyz): the forms along the three axes."""
    loc = term.local(_corners(X, T))
    us = [term.along(loc, E) for E in _axes(len(T))]
    g_t = np.stack([term.grad(loc, u) for u in us], 2)       # (M, corner, axis)
    g = _scatter(len(X), T, g_t)
    if not hessian:
        return term.value(loc), g, None
    H = np.empty((len(T), 3, 3, 3, 3))                       # (M, p, i, q, j)
    for i in range(3):
        for j in range(3):
            H[:, :, i, :, j] = term.hess(loc, us[i], us[j])
    return term.value(loc), g, H.reshape(len(T), 9, 9)


def axis_gradient(term: Term, X, T, axis: int) -> np.ndarray:
    """(N,) derivative of ``term`` with respect to each vertex's coordinate ``axis``."""
    loc = term.local(_corners(X, T))
    g_t = term.grad(loc, term.along(loc, _axes(len(T))[axis]))
    return np.bincount(T.ravel(), weights=g_t.ravel(), minlength=len(X))


def area_terms(X, T, hessian=True):
    """Total area [m^2], (N, 3) gradient [m] and (M, 9, 9) Hessian blocks [-].

    Examples
    --------
    >>> X = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0]]); T = np.array([[0, 1, 2]])
    >>> A, g, H = area_terms(X, T)
    >>> float(A)
    0.5
    """
    return in_xyz(AREA, X, T, hessian)


def volume_terms(X, T, hessian=True):
    """Enclosed volume [m^3] (closed by z = 0), gradient [m^2] and Hessian blocks [m].

    Examples
    --------
    >>> X = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> T = np.array([[1, 2, 3]])  # the slanted face of the unit tetrahedron
    >>> round(float(volume_terms(X, T)[0]), 12)
    0.166666666667
    """
    return in_xyz(VOLUME, X, T, hessian)


def gravity_terms(X, T, hessian=True):
    """Z = integral of z over the drop volume [m^4], gradient [m^3], Hessian blocks [m^2].

    Examples
    --------
    >>> X = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> T = np.array([[1, 2, 3]])  # unit tetrahedron: int z dV = 1/24
    >>> round(float(gravity_terms(X, T)[0]) * 24, 12)
    1.0
    """
    return in_xyz(GRAVITY, X, T, hessian)


def area_s(X, T, Dt, hessian=True, corners=None):
    """Area [m^2] with per-triangle gradient (M, 3) and Hessian (M, 3, 3) in move
    coordinates (``Dt`` = ``D[T]``, (M, 3, 3))."""
    return in_moves(AREA, X, T, Dt, hessian, corners)


def volume_s(X, T, Dt, hessian=True, corners=None):
    """Volume [m^3] with per-triangle gradient and Hessian in move coordinates."""
    return in_moves(VOLUME, X, T, Dt, hessian, corners)


def gravity_s(X, T, Dt, hessian=True, corners=None):
    """int z dV [m^4] with per-triangle gradient and Hessian in move coordinates."""
    return in_moves(GRAVITY, X, T, Dt, hessian, corners)
