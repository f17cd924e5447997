"""Inverse dynamics (RNEA) of a serial chain at many samples in one compiled loop.

pinocchio's RNEA costs about a microsecond a sample from Python, most of a verified batch.
This is the same recursion (pinocchio's local-frame RNEA: placement, joint motion about or
along its axis, inertia, gravity, armature) for chains of one-axis revolute and prismatic
joints, compiled by numba for a loop over all samples; `tests/unit/test_rnea.py` holds it to
`pinocchio.rnea`. Its constants come from the pinocchio model once per call.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numba
import numpy as np


@dataclass(frozen=True)
class Chain:
    """The model's constants per joint, in chain order; every joint moves one coordinate."""

    parent: np.ndarray  # (n,) index of the parent joint, -1 for the base
    rotation: np.ndarray  # (n, 3, 3) placement in the parent at q = 0
    translation: np.ndarray  # (n, 3)
    axis: np.ndarray  # (n, 3) unit axis in the joint frame
    prismatic: np.ndarray  # (n,) True where the joint slides along its axis
    mass: np.ndarray  # (n,)
    com: np.ndarray  # (n, 3) centre of mass in the joint frame
    inertia: np.ndarray  # (n, 3, 3) rotational inertia about the centre of mass
    armature: np.ndarray  # (n,)
    gravity: np.ndarray  # (3,) in the base frame


def chain(model: Any) -> Chain | None:
    """The constants of a pinocchio model whose every joint has one coordinate in order; None otherwise."""
    import pinocchio as pin

    n = model.njoints - 1
    if model.nq != n or model.nv != n or list(model.idx_qs)[1:] != list(range(n)) or list(model.idx_vs)[1:] != list(range(n)):
        return None
    data = model.createData()
    motions = []
    for k in range(n):  # at q = 0 with only coordinate k moving, joint k's velocity is its motion subspace
        pin.forwardKinematics(model, data, np.zeros(n), np.eye(n)[k])
        motions.append(data.v[k + 1].vector.copy())
    motion = np.array(motions)
    linear, angular = motion[:, :3], motion[:, 3:]
    prismatic = np.linalg.norm(angular, axis=1) == 0.0
    if not np.all(np.where(prismatic, True, np.linalg.norm(linear, axis=1) == 0.0)):
        return None  # a screw joint or a revolute one off its frame's origin
    placements, inertias = list(model.jointPlacements)[1:], list(model.inertias)[1:]
    return Chain(
        parent=np.array(list(model.parents)[1:]) - 1,
        rotation=np.array([m.rotation for m in placements]),
        translation=np.array([m.translation for m in placements]),
        axis=np.where(prismatic[:, None], linear, angular),
        prismatic=prismatic,
        mass=np.array([i.mass for i in inertias]),
        com=np.array([i.lever for i in inertias]),
        inertia=np.array([i.inertia for i in inertias]),
        armature=np.asarray(model.armature, float).copy(),
        gravity=np.asarray(model.gravity.linear, float).copy(),
    )


def rnea(c: Chain, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """Joint torques (forces) of `c` at every sample of q, qd, qdd (n_t, n_joints): pinocchio's rnea per row."""
    q, qd, qdd = (np.ascontiguousarray(np.asarray(x, float).T) for x in (q, qd, qdd))  # a row per joint
    cos, sin, slide = np.cos(q), np.sin(q), np.zeros_like(q)
    cos[c.prismatic], sin[c.prismatic], slide[c.prismatic] = 1.0, 0.0, q[c.prismatic]
    tau = np.empty_like(q)
    _rnea(c.parent, c.rotation, c.translation, c.axis, c.prismatic.astype(float), c.mass, c.com, c.inertia,
          c.armature, c.gravity, cos, sin, slide, qd, qdd, tau)
    return tau.T


def compiled(**options: Any) -> Any:
    """numba.njit, its machine code cached on disk where numba finds a writable folder (beside this file, or the
    user's cache folder, $NUMBA_CACHE_DIR); with none (a read-only install and no writable home) it compiles
    afresh in each process, a few seconds once, rather than fail."""

    def wrap(function: Any) -> Any:
        try:
            return numba.njit(cache=True, **options)(function)
        except RuntimeError:  # numba's "cannot cache function ...: no locator available for file ..."
            return numba.njit(**options)(function)

    return wrap


BLOCK = 512  # samples worked on together: every joint's state for them stays in cache


@compiled(inline="always")
def _cross(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> tuple[float, float, float]:
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@compiled()
def _rnea(parent, rotation, translation, axis, prismatic, mass, com, inertia, armature, gravity,  # noqa: ANN001, ANN202
          cos, sin, slide, qd, qdd, tau):
    """The recursion, BLOCK samples at a time: velocities and accelerations out from the base, forces back in.

    Slot 0 of the state is the base (at rest, accelerating against gravity), slot i + 1 joint i, all in
    the joint's own frame. Each step is a loop over samples on a few arrays, so it runs on vector registers.
    """
    n, n_t = cos.shape
    w, v, dw, dv = np.zeros((n + 1, 3, BLOCK)), np.zeros((n + 1, 3, BLOCK)), np.zeros((n + 1, 3, BLOCK)), np.zeros((n + 1, 3, BLOCK))
    f, m = np.zeros((n + 1, 3, BLOCK)), np.zeros((n + 1, 3, BLOCK))  # force and moment
    r, p = np.empty((n, 9, BLOCK)), np.empty((n, 3, BLOCK))  # joint -> parent at each sample, r row-major
    for a in range(3):
        dv[0, a, :] = -gravity[a]
    for start in range(0, n_t, BLOCK):
        size = min(BLOCK, n_t - start)
        for i in range(n):
            _transform(rotation[i], translation[i], axis[i], cos[i, start:start + size], sin[i, start:start + size],
                       slide[i, start:start + size], r[i], p[i])
            j = parent[i] + 1
            rate, accel = qd[i, start:start + size], qdd[i, start:start + size]
            turn, push = rate * (1.0 - prismatic[i]), rate * prismatic[i]  # S qd: about or along the axis
            _turned(r[i], w[j], axis[i], turn, w[i + 1])
            _moved(r[i], p[i], w[j], v[j], axis[i], push, v[i + 1])
            _turned(r[i], dw[j], axis[i], accel * (1.0 - prismatic[i]), dw[i + 1])
            _moved(r[i], p[i], dw[j], dv[j], axis[i], accel * prismatic[i], dv[i + 1])
            _bias(w[i + 1], axis[i], turn, dw[i + 1])  # w x S qd: angular for revolute joints
            _bias(v[i + 1], axis[i], turn, dv[i + 1])
            _bias(w[i + 1], axis[i], push, dv[i + 1])  # and linear for prismatic ones
            _force(mass[i], com[i], inertia[i], w[i + 1], v[i + 1], dw[i + 1], dv[i + 1], f[i + 1], m[i + 1])
        for i in range(n - 1, -1, -1):
            j = parent[i] + 1
            _torque(axis[i], prismatic[i], armature[i], qdd[i, start:start + size], f[i + 1], m[i + 1],
                    tau[i, start:start + size])
            _push(r[i], p[i], f[i + 1], m[i + 1], f[j], m[j], size)
        f[0] = 0.0
        m[0] = 0.0
    return tau


@compiled()
def _transform(ro, tr, u, cos, sin, slide, r, p):  # noqa: ANN001, ANN202
    """R = placement Rodrigues(u, q) (c I + s [u]x + (1 - c) u u^T); p = placement + placement u x (prismatic)."""
    u0, u1, u2 = u
    (o00, o01, o02), (o10, o11, o12), (o20, o21, o22) = ro[0], ro[1], ro[2]
    t0, t1, t2 = tr
    s0, s1, s2 = o00 * u0 + o01 * u1 + o02 * u2, o10 * u0 + o11 * u1 + o12 * u2, o20 * u0 + o21 * u1 + o22 * u2
    for s in range(cos.size):
        cq, sq = cos[s], sin[s]
        k = 1.0 - cq
        e00, e01, e02 = k * u0 * u0 + cq, k * u0 * u1 - sq * u2, k * u0 * u2 + sq * u1
        e10, e11, e12 = k * u1 * u0 + sq * u2, k * u1 * u1 + cq, k * u1 * u2 - sq * u0
        e20, e21, e22 = k * u2 * u0 - sq * u1, k * u2 * u1 + sq * u0, k * u2 * u2 + cq
        r[0, s], r[1, s], r[2, s] = o00 * e00 + o01 * e10 + o02 * e20, o00 * e01 + o01 * e11 + o02 * e21, o00 * e02 + o01 * e12 + o02 * e22
        r[3, s], r[4, s], r[5, s] = o10 * e00 + o11 * e10 + o12 * e20, o10 * e01 + o11 * e11 + o12 * e21, o10 * e02 + o11 * e12 + o12 * e22
        r[6, s], r[7, s], r[8, s] = o20 * e00 + o21 * e10 + o22 * e20, o20 * e01 + o21 * e11 + o22 * e21, o20 * e02 + o21 * e12 + o22 * e22
        p[0, s], p[1, s], p[2, s] = t0 + s0 * slide[s], t1 + s1 * slide[s], t2 + s2 * slide[s]


@compiled()
def _turned(r, pw, u, rate, w):  # noqa: ANN001, ANN202
    """w = R^T pw + u rate: an angular quantity of the parent in this frame, plus the joint's own."""
    u0, u1, u2 = u
    for s in range(rate.size):
        w[0, s] = r[0, s] * pw[0, s] + r[3, s] * pw[1, s] + r[6, s] * pw[2, s] + u0 * rate[s]
        w[1, s] = r[1, s] * pw[0, s] + r[4, s] * pw[1, s] + r[7, s] * pw[2, s] + u1 * rate[s]
        w[2, s] = r[2, s] * pw[0, s] + r[5, s] * pw[1, s] + r[8, s] * pw[2, s] + u2 * rate[s]


@compiled()
def _moved(r, p, pw, pv, u, rate, v):  # noqa: ANN001, ANN202
    """v = R^T (pv - p x pw) + u rate: a linear quantity of the parent in this frame, plus the joint's own."""
    u0, u1, u2 = u
    for s in range(rate.size):
        x0, x1, x2 = _cross(p[0, s], p[1, s], p[2, s], pw[0, s], pw[1, s], pw[2, s])
        x0, x1, x2 = pv[0, s] - x0, pv[1, s] - x1, pv[2, s] - x2
        v[0, s] = r[0, s] * x0 + r[3, s] * x1 + r[6, s] * x2 + u0 * rate[s]
        v[1, s] = r[1, s] * x0 + r[4, s] * x1 + r[7, s] * x2 + u1 * rate[s]
        v[2, s] = r[2, s] * x0 + r[5, s] * x1 + r[8, s] * x2 + u2 * rate[s]


@compiled()
def _bias(x, u, rate, a):  # noqa: ANN001, ANN202
    """a += (x x u) rate: the joint's motion seen from the moving frame (v x S qd)."""
    u0, u1, u2 = u
    for s in range(rate.size):
        c0, c1, c2 = _cross(x[0, s], x[1, s], x[2, s], u0, u1, u2)
        a[0, s] += c0 * rate[s]
        a[1, s] += c1 * rate[s]
        a[2, s] += c2 * rate[s]


@compiled()
def _force(mi, c, g, w, v, dw, dv, f, m):  # noqa: ANN001, ANN202
    """f = I a + v x* (I v), where I (v, w) = (mass (v - c x w), Ic w + c x that)."""
    c0, c1, c2 = c
    (g00, g01, g02), (g10, g11, g12), (g20, g21, g22) = g[0], g[1], g[2]
    for s in range(f.shape[1]):
        w0, w1, w2 = w[0, s], w[1, s], w[2, s]
        v0, v1, v2 = v[0, s], v[1, s], v[2, s]
        a0, a1, a2 = dw[0, s], dw[1, s], dw[2, s]
        x0, x1, x2 = _cross(c0, c1, c2, w0, w1, w2)
        h0, h1, h2 = mi * (v0 - x0), mi * (v1 - x1), mi * (v2 - x2)
        x0, x1, x2 = _cross(c0, c1, c2, h0, h1, h2)
        k0 = g00 * w0 + g01 * w1 + g02 * w2 + x0
        k1 = g10 * w0 + g11 * w1 + g12 * w2 + x1
        k2 = g20 * w0 + g21 * w1 + g22 * w2 + x2
        x0, x1, x2 = _cross(c0, c1, c2, a0, a1, a2)
        f0, f1, f2 = mi * (dv[0, s] - x0), mi * (dv[1, s] - x1), mi * (dv[2, s] - x2)
        x0, x1, x2 = _cross(c0, c1, c2, f0, f1, f2)
        n0 = g00 * a0 + g01 * a1 + g02 * a2 + x0
        n1 = g10 * a0 + g11 * a1 + g12 * a2 + x1
        n2 = g20 * a0 + g21 * a1 + g22 * a2 + x2
        x0, x1, x2 = _cross(w0, w1, w2, h0, h1, h2)
        f[0, s], f[1, s], f[2, s] = f0 + x0, f1 + x1, f2 + x2
        x0, x1, x2 = _cross(w0, w1, w2, k0, k1, k2)
        y0, y1, y2 = _cross(v0, v1, v2, h0, h1, h2)
        m[0, s], m[1, s], m[2, s] = n0 + x0 + y0, n1 + x1 + y1, n2 + x2 + y2


@compiled()
def _torque(u, pri, armature, qdd, f, m, tau):  # noqa: ANN001, ANN202
    """The joint's share of its force: S^T f, plus the motor's armature."""
    u0, u1, u2 = u
    for s in range(tau.size):
        fu = f[0, s] * u0 + f[1, s] * u1 + f[2, s] * u2
        mu = m[0, s] * u0 + m[1, s] * u1 + m[2, s] * u2
        tau[s] = (1.0 - pri) * mu + pri * fu + armature * qdd[s]


@compiled()
def _push(r, p, f, m, pf, pm, size):  # noqa: ANN001, ANN202
    """The force into the parent's frame and onto the parent's: R f, R n + p x R f."""
    for s in range(size):
        x0 = r[0, s] * f[0, s] + r[1, s] * f[1, s] + r[2, s] * f[2, s]
        x1 = r[3, s] * f[0, s] + r[4, s] * f[1, s] + r[5, s] * f[2, s]
        x2 = r[6, s] * f[0, s] + r[7, s] * f[1, s] + r[8, s] * f[2, s]
        y0, y1, y2 = _cross(p[0, s], p[1, s], p[2, s], x0, x1, x2)
        pf[0, s] += x0
        pf[1, s] += x1
        pf[2, s] += x2
        pm[0, s] += r[0, s] * m[0, s] + r[1, s] * m[1, s] + r[2, s] * m[2, s] + y0
        pm[1, s] += r[3, s] * m[0, s] + r[4, s] * m[1, s] + r[5, s] * m[2, s] + y1
        pm[2, s] += r[6, s] * m[0, s] + r[7, s] * m[1, s] + r[8, s] * m[2, s] + y2
