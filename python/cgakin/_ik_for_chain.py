"""cgakin.ik.for_chain: recognise the closed-form family of a chain (a URDF's, say) and
solve it by spheres in the chain's own frames and joint conventions.  Re-exported by
:mod:`cgakin.ik`.

Recognition reads the chain's axis lines at q = 0 only:

1. The family's shape: which axes meet or are parallel (UR: axes 2-4 parallel; OPW:
   axes 4-6 meet in the wrist centre, axes 2 and 3 parallel; SRS: axes 1-3 meet in the
   shoulder, 5-7 in the wrist centre).  The first test that fails is the reason.
2. The family's lengths, up to sign, as distances between those lines.
3. The map between the two: the base motor B (the model's axes 1 and 2 onto the
   chain's), then joint by joint the model's angle o_k at the chain's zero and the sign
   s_k of the chain's axis (a depth-first search: where two axes meet, turning by pi and
   flipping the next axis are both possible, and only a later axis tells them apart),
   then the tool F = (B T_model(o))^-1 T_chain(0).
4. The check: T_chain(q) = B T_model(s q + o) F at random q; its worst departure is
   ``mismatch`` (relative to the arm's size).  Signs of the lengths are tried until one
   passes.
"""
from __future__ import annotations

import numpy as np

from . import _ik_polish as _polish
from ._ik_6r import OpwArm, SphericalWristArm, UrArm
from ._ik_7r import SrsArm
from ._ik_results import IkBatch, IkBranches
from .geometry import decompose

__all__ = ["for_chain", "ChainIk"]

_TWO_PI = 2.0 * np.pi


def _wrap(x):
    return np.pi - np.mod(np.pi - np.asarray(x, float), _TWO_PI)


def _lines(chain, q):
    out = []
    for L in chain.lines(np.asarray(q, float)):
        d = decompose(L)
        out.append((np.asarray(d.direction, float), np.asarray(d.location, float)))
    return out


def _closest(a, b):
    """Closest points of lines a = (d, p), b = (d, p): (pa, pb, distance, parallel)."""
    (d1, p1), (d2, p2) = a, b
    n = np.cross(d1, d2)
    w = p1 - p2
    if np.linalg.norm(n) < 1e-9:
        pb = p2 + np.dot(p1 - p2, d2) * d2
        return p1, pb, float(np.linalg.norm(p1 - pb)), True
    A = np.array([[d1 @ d1, -d1 @ d2], [d1 @ d2, -d2 @ d2]])
    s, t = np.linalg.solve(A, [-d1 @ w, -d2 @ w])
    pa, pb = p1 + s * d1, p2 + t * d2
    return pa, pb, float(np.linalg.norm(pa - pb)), False


class _NotFamily(Exception):
    pass


def _meet(L, i, j, size, tol, dep):
    pa, pb, dist, par = _closest(L[i], L[j])
    dep[f"axes {i + 1} and {j + 1} meet"] = dist / size
    if par or dist > tol * size:
        raise _NotFamily(f"axes {i + 1} and {j + 1} do not meet (distance {dist:.3g}{', parallel' if par else ''})")
    return 0.5 * (pa + pb)


def _parallel(L, i, j, size, tol, dep):
    sin = float(np.linalg.norm(np.cross(L[i][0], L[j][0])))
    dep[f"axes {i + 1} and {j + 1} parallel"] = sin
    if sin > tol:
        raise _NotFamily(f"axes {i + 1} and {j + 1} are not parallel (by {sin:.3g} rad)")
    (d, p), q = L[i], L[j][1]
    r = (q - p) - np.dot(q - p, d) * d  # the distance across, measured from axis i
    return float(np.linalg.norm(r))


def _on_line(L, i, x, size, tol, dep):
    d, p = L[i]
    r = (x - p) - np.dot(x - p, d) * d
    dep[f"axis {i + 1} through the meeting point"] = float(np.linalg.norm(r)) / size
    if np.linalg.norm(r) > tol * size:
        raise _NotFamily(f"axis {i + 1} misses the point where the others meet (by {np.linalg.norm(r):.3g})")


def _signed(*mags):
    """Every sign combination of the signed magnitudes (zeros once), the given signs first:
    the published conventions (a UR's negative a2, a3) come out when they fit."""
    out = [()]
    for m in mags:
        out = [c + (v,) for c in out for v in ((m, -m) if m != 0 else (0.0,))]
    return out


def _candidates(family, L, T0, size, tol, dep):
    """The model arms whose lengths the chain's home lines L give (step 2), or _NotFamily;
    dep collects how far each property of the family is from holding (relative)."""
    m, par, on = (lambda i, j: _meet(L, i, j, size, tol, dep)), (lambda i, j: _parallel(L, i, j, size, tol, dep)), (
        lambda i, x: _on_line(L, i, x, size, tol, dep))
    if family == "srs":
        S = m(0, 1)
        on(2, S)
        E, W = m(2, 3), m(4, 5)
        on(3, E), on(4, E), on(6, W)
        d_bs, d_wf = abs(float(S @ L[0][0])), abs(float((T0[:3, 3] - W) @ L[6][0]))
        return [SrsArm(d_bs, np.linalg.norm(E - S), np.linalg.norm(W - E), d_wf, limits=_open(7))]
    if family == "ur":
        S = m(0, 1)
        a2, a3 = par(1, 2), par(2, 3)
        X45, X56 = m(3, 4), m(4, 5)
        d4, d5 = abs(float((X45 - S) @ L[1][0])), float(np.linalg.norm(X56 - X45))
        d6 = abs(float((T0[:3, 3] - X56) @ L[5][0]))
        return [UrArm(abs(float(S @ L[0][0])), *c, limits=_open(6)) for c in _signed(-a2, -a3, d4, d5, d6)]
    # opw: axis 1 and 2 skew by a1, axes 2 and 3 parallel, axes 4-6 meet in the wrist centre.
    p1, p2, a1, parallel = _closest(L[0], L[1])
    if parallel:
        raise _NotFamily("axes 1 and 2 are parallel")
    c2 = par(1, 2)
    X4, a2 = _closest(L[2], L[3])[1], _closest(L[2], L[3])[2]
    W = m(3, 4)
    on(5, W)
    b = abs(float((W - p2) @ L[1][0]))
    c1, c3, c4 = abs(float(p1 @ L[0][0])), float(np.linalg.norm(W - X4)), abs(float((T0[:3, 3] - W) @ L[5][0]))
    return [OpwArm(s1, s2, sb, c1, c2, c3, c4, limits=_open(6)) for s1, s2, sb in _signed(a1, -a2, b)]


def _open(n):
    return (np.full(n, -4 * np.pi), np.full(n, 4 * np.pi))


def _frame(a, b):
    """A frame on line a: origin where the common perpendicular to b leaves a, z along a, x
    along that perpendicular (or a x b where they meet)."""
    pa, pb, dist, _ = _closest(a, b)
    z = a[0]
    x = (pb - pa) / dist if dist > 1e-12 else np.cross(a[0], b[0])
    x = x - (x @ z) * z
    x /= np.linalg.norm(x)
    F = np.eye(4)
    F[:3, 0], F[:3, 1], F[:3, 2], F[:3, 3] = x, np.cross(z, x), z, pa
    return F


def _moved(B, line):
    d, p = line
    return B[:3, :3] @ d, B[:3, :3] @ p + B[:3, 3]


def _rot(axis, theta, line):
    """The line turned by theta about the axis line (d, c)."""
    a, c = axis
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    R = np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K
    return R @ line[0], c + R @ (line[1] - c)


def _same(a, b, size, tol):
    """+1 or -1 if the lines coincide (with that relative direction), else 0."""
    if np.linalg.norm(np.cross(a[0], b[0])) > tol:
        return 0
    r = (a[1] - b[1]) - np.dot(a[1] - b[1], b[0]) * b[0]
    return 0 if np.linalg.norm(r) > tol * size else (1 if a[0] @ b[0] > 0 else -1)


def _turns(axis, L0, target, size, tol):
    """Angles theta about the axis and signs with rot(axis, theta, L0) = sign * target."""
    a, c = axis
    out = []
    for sgn in (1, -1):
        if np.linalg.norm(np.cross(L0[0], a)) > 1e-9:
            u, v = L0[0] - (L0[0] @ a) * a, sgn * target[0] - (sgn * target[0] @ a) * a
        else:
            u = (L0[1] - c) - ((L0[1] - c) @ a) * a
            v = (target[1] - c) - ((target[1] - c) @ a) * a
        if np.linalg.norm(u) < 1e-12 * size or np.linalg.norm(v) < 1e-12 * size:
            theta = 0.0
        else:
            theta = float(np.arctan2(a @ np.cross(u, v), u @ v))
        if _same(_rot(axis, theta, L0), target, size, tol) == sgn:
            out.append((theta, sgn))
    return out


def _search(model, B, Lt, o, s, k, size, tol):
    """Depth-first over joints k..n-2: every (o, s) placing the model's axes on the chain's."""
    n = len(Lt)
    if k == n - 1:
        yield o.copy(), s.copy()
        return
    Lm = _lines(model.chain(), o)
    axis = _moved(B, Lm[k])
    for theta, sgn in _turns(axis, _moved(B, Lm[k + 1]), Lt[k + 1], size, tol):
        o[k], s[k + 1] = theta, sgn
        yield from _search(model, B, Lt, o, s, k + 1, size, tol)
    o[k] = 0.0


def _fit(model, chain, Lt, size, tol, rng_q):
    """The map (B, o, s, F) of step 3 that passes the check of step 4, and its mismatch."""
    n = chain.dof
    T0 = chain.fk(np.zeros(n))
    A = chain.fk_batch(rng_q)  # the chain's poses of the check, the same for every candidate map
    Lm0 = _lines(model.chain(), np.zeros(n))
    best = None
    for s1, s2 in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        B = _frame((s1 * Lt[0][0], Lt[0][1]), (s2 * Lt[1][0], Lt[1][1])) @ np.linalg.inv(_frame(Lm0[0], Lm0[1]))
        if _same(_moved(B, Lm0[0]), Lt[0], size, tol) != s1 or _same(_moved(B, Lm0[1]), Lt[1], size, tol) == 0:
            continue
        s0 = np.ones(n)
        s0[0] = s1
        s0[1] = _same(_moved(B, Lm0[1]), Lt[1], size, tol)
        for o, s in _search(model, B, Lt, np.zeros(n), s0, 1, size, tol):
            o = _wrap(o)
            F = np.linalg.inv(B @ model.fk(o)) @ T0
            M = B @ model.fk(rng_q * s + o) @ F
            gap = np.abs(A - M)
            gap[:, :3, 3] /= size
            m = float(gap.max())
            if best is None or m < best[-1]:
                best = (B, o, s, F, m)
            if m <= 1e-9:
                return best
    return best


class ChainIk:
    """A closed-form solver fitted to a chain by :func:`for_chain`: the family's arm
    (``solver``: a :class:`UrArm`, :class:`OpwArm`, :class:`SphericalWristArm` or
    :class:`SrsArm`) and the map between
    the two, T_chain(q) = base @ solver.fk(signs * q + offsets) @ tool.

    :meth:`ik` answers in the chain's own joint angles (wrapped to (-pi, pi]), with the
    solver's verdicts and labels; ``within_limits`` uses the chain's limits (up to whole
    turns).  ``mismatch``: the largest departure of that map from the chain's fk at the
    random joint vectors of the check (relative: translations divided by the arm's size).
    ``departures``: how far each property of the family is from holding in the chain
    (distances / size, sines of angles).  ``polished``: the chain is close to the family but
    not of it (mismatch above 1e-9; for_chain with a larger ``tol``), so every closed-form
    branch is a seed of Gauss-Newton on the exact chain and only the answers that reach the
    pose to 1e-10 are returned (distinct to 1e-7 rad).
    """

    def __init__(self, chain, family, solver, base, offsets, signs, tool, mismatch, size=1.0, departures=None):
        self.chain, self.family, self.solver = chain, family, solver
        self.base, self.offsets, self.signs, self.tool, self.mismatch = base, offsets, signs, tool, mismatch
        self.size, self.departures = size, dict(departures or {})
        self.polished = mismatch > 1e-9
        self._base_inv, self._tool_inv = np.linalg.inv(base), np.linalg.inv(tool)
        self._lower, self._upper = np.asarray(chain.lower, float), np.asarray(chain.upper, float)

    def __repr__(self):
        return f"ChainIk(family={self.family!r}, solver={self.solver!r}, mismatch={self.mismatch:.2g})"

    def fk(self, q) -> np.ndarray:
        """The chain's own fk: q (dof,) -> (4,4)."""
        return self.chain.fk(q)

    def _to_chain(self, qm):
        return _wrap((np.asarray(qm) - self.offsets) * self.signs)

    def _inside(self, q):
        inside = np.ones(q.shape[:-1], bool)
        for i in range(q.shape[-1]):
            qi = q[..., i]
            inside &= ((qi >= self._lower[i]) & (qi <= self._upper[i])) | (
                (qi + _TWO_PI >= self._lower[i]) & (qi + _TWO_PI <= self._upper[i])) | (
                (qi - _TWO_PI >= self._lower[i]) & (qi - _TWO_PI <= self._upper[i]))
        return inside

    def _arm_angle_gap(self, psi):
        """For an SRS arm: q -> the fitted model's arm angle of q minus psi (wrapped), the
        polish's 7th equation; None for a 6R arm."""
        if self.family != "srs":
            return None
        p = 0.0 if psi is None else float(psi)
        return lambda q: float(np.angle(np.exp(1j * (self.solver.arm_angle(self.signs * q + self.offsets) - p))))

    def _model_pose(self, pose):
        pose = np.asarray(pose, float)
        return self._base_inv @ pose @ self._tool_inv

    def ik(self, pose, psi=None) -> IkBranches:
        """Every branch of a (4,4) pose of the chain's tip (at the arm angle ``psi`` for an SRS
        arm, default 0, measured in the solver's frame): an :class:`IkBranches` in the chain's
        joint angles."""
        T = np.asarray(pose, float)
        if T.shape != (4, 4):
            raise ValueError(f"pose: expected shape (4,4), got {T.shape}")
        if psi is not None and self.family != "srs":
            raise ValueError(f"psi: only an SRS arm has an arm angle, this chain is {self.family!r}")
        Tm = self._model_pose(T)
        r = self.solver.ik(Tm, 0.0 if psi is None else psi) if self.family == "srs" else self.solver.ik(Tm)
        q, labels = self._to_chain(r.solutions), list(r.labels)
        if self.polished:
            q, labels = self._polished(T, Tm, q, labels, psi)
        return IkBranches(r.reach, r.reason, q, labels, self._inside(q) if len(q) else np.zeros(0, bool))

    def _polished(self, T, Tm, q, labels, psi):
        """The closed-form branches polished on the exact chain; where fewer than 8 survive
        (next to a fold or the shoulder cylinder, the model's verdict may differ from the
        chain's), also the branches of the target moved by 3 and 30 mismatches towards and
        away from the model's origin, as seeds."""
        gap = self._arm_angle_gap(psi)
        seeds, labs = [q], list(labels)
        if len(q) < 8:
            for f in (1 - 3 * self.mismatch, 1 + 3 * self.mismatch, 1 - 30 * self.mismatch, 1 + 30 * self.mismatch):
                Tf = Tm.copy()
                Tf[:3, 3] *= f
                r = self.solver.ik(Tf, 0.0 if psi is None else psi) if self.family == "srs" else self.solver.ik(Tf)
                seeds.append(self._to_chain(r.solutions))
                labs += list(r.labels)
        Q = np.concatenate([x.reshape(-1, self.chain.dof) for x in seeds])
        if not len(Q):
            return Q, []
        Q, ok = _polish.polish(self.chain, T, Q, self.size, gap)
        keep = _polish.distinct(Q, ok)
        return _wrap(Q[keep]), [lab for lab, k in zip(labs, keep) if k]

    def ik_batch(self, poses, psi=None) -> IkBatch:
        """IK of N poses (N,4,4) in the solver's 8 fixed slots, in the chain's joint angles."""
        T = np.asarray(poses, float)
        if T.ndim != 3 or T.shape[1:] != (4, 4):
            raise ValueError(f"poses: expected shape (N,4,4), got {T.shape}")
        Tm = self._base_inv @ T @ self._tool_inv
        if psi is not None and self.family != "srs":
            raise ValueError(f"psi: only an SRS arm has an arm angle, this chain is {self.family!r}")
        b = self.solver.ik_batch(Tm, 0.0 if psi is None else psi) if self.family == "srs" else self.solver.ik_batch(Tm)
        q, valid = self._to_chain(b.solutions), b.valid.copy()
        if self.polished:  # per pose, as ik (a Python loop: the exact chain has no closed form)
            q[:], valid[:] = np.nan, False
            extra = b.extra.copy()
            for i in range(len(q)):
                r = self.ik(T[i], None if psi is None else float(np.broadcast_to(psi, len(q))[i]))
                for lab, x in zip(r.labels, r.solutions):
                    k = b.labels.index(lab)
                    if valid[i, k]:
                        extra[i] += 1
                    else:
                        q[i, k], valid[i, k] = x, True
            return IkBatch(q, valid, valid & self._inside(np.nan_to_num(q)), b.reach_code, b.reason_code, b.labels,
                           extra)
        return IkBatch(q, valid, valid & self._inside(np.nan_to_num(q)), b.reach_code, b.reason_code, b.labels,
                       b.extra)


_FAMILIES = {6: ("ur", "opw", "spherical"), 7: ("srs",)}


def _spherical(chain, size, tol, rng_q, why):
    """The general spherical-wrist solver built on the chain itself (no map: B = F = I, s = 1,
    o = 0); its mismatch is the worst pose error of its answers at the random q of the check
    (0 up to rounding for an exact chain; the departure of a near one, then polished)."""
    reason = SphericalWristArm.why_not(chain, tol)
    if reason:
        why.append(f"spherical: {reason}")
        return None
    solver = SphericalWristArm(chain, tol)
    worst = 0.0
    for q in rng_q:
        T = chain.fk(q)
        for x in solver.ik(T).solutions:
            g = np.abs(chain.fk(x) - T)
            g[:3, 3] /= size
            worst = max(worst, float(g.max()))
    m = worst if worst > 1e-10 else 0.0
    n = chain.dof
    dep = {"wrist axes meet, shoulder placeable (why_not at tol)": 0.0}
    return ChainIk(chain, "spherical", solver, np.eye(4), np.zeros(n), np.ones(n), np.eye(4), m, size, dep)


def for_chain(chain, tol: float = 1e-9) -> ChainIk:
    """The closed-form solver by spheres that fits ``chain`` (a :class:`cgakin.Chain`, e.g.
    from a URDF): a :class:`ChainIk` over a :class:`UrArm` (three parallel middle axes),
    an :class:`OpwArm` (ortho-parallel, spherical wrist), a :class:`SphericalWristArm`
    (any other 6R with a spherical wrist whose axes 1-2 meet or 2-3 are parallel) or an
    :class:`SrsArm` (7R, spherical shoulder and wrist), in the chain's own base, tool, joint zeros and joint
    senses.  ``tol``: how exactly the axes must meet or be parallel (relative to the
    arm's size; 1e-9 for a URDF's exact geometry).  A calibrated arm whose axes miss the
    family by a little: a larger ``tol`` (say 1e-3) fits the family's model to it and
    returns a polished solver (``ChainIk.polished``; ``mismatch`` and ``departures`` say how
    far from the family the arm is).  ValueError when no family fits,
    naming for each family the first property the chain lacks (Chain.ik remains the
    solver of such a chain, e.g. the Franka Panda)."""
    tol = float(tol)
    if not (np.isfinite(tol) and 0 < tol < 0.1):
        raise ValueError(f"tol: expected a number in (0, 0.1), got {tol}")
    n = chain.dof
    if n not in _FAMILIES or chain.n_axes != n or any(t != "revolute" for t in chain.joint_types):
        raise ValueError(f"chain: no closed-form family fits: expected 6 or 7 revolute joints without mimic joints, got "
                         f"{chain.n_axes} axes ({', '.join(chain.joint_types)})")
    Lt = _lines(chain, np.zeros(n))
    T0 = chain.fk(np.zeros(n))
    size = max(1e-300, sum(np.linalg.norm(Lt[i + 1][1] - Lt[i][1]) for i in range(n - 1)) + np.linalg.norm(T0[:3, 3]))
    rng_q = np.random.default_rng(0).uniform(-np.pi, np.pi, (16, n))
    why = []
    for family in _FAMILIES[n]:
        if family == "spherical":
            fit = _spherical(chain, size, tol, rng_q, why)
            if fit is not None:
                return fit
            continue
        try:
            dep = {}
            models = _candidates(family, Lt, T0, size, tol, dep)
        except _NotFamily as e:
            why.append(f"{family}: {e}")
            continue
        best = None
        for model in models:
            fit = _fit(model, chain, Lt, size, max(tol, 1e-9), rng_q)
            if fit is not None and (best is None or fit[-1] < best[1][-1]):
                best = (model, fit)
            if best is not None and best[1][-1] <= 1e-9:
                break
        if best is not None and best[1][-1] <= max(1e-9, 10 * tol):
            model, (B, o, s, F, m) = best
            a, b = s * np.asarray(chain.lower, float) + o, s * np.asarray(chain.upper, float) + o
            lo_m, hi_m = np.minimum(a, b), np.maximum(a, b)  # an unlimited joint: any turn
            lo_m, hi_m = np.where(np.isfinite(lo_m), lo_m, -4 * np.pi), np.where(np.isfinite(hi_m), hi_m, 4 * np.pi)
            solver = type(model)(*model.parameters.values(), limits=(lo_m, hi_m))
            return ChainIk(chain, family, solver, B, o, s, F, m, size, dep)
        why.append(f"{family}: the axes have the family's shape but no map of its model fits "
                   f"(best mismatch {best[1][-1]:.3g})" if best else f"{family}: no map of the model onto the axes")
    raise ValueError("chain: no closed-form family fits (" + "; ".join(why) + "); Chain.ik solves it numerically")
