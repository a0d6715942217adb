"""An independent oracle of the 5-DOF "position + gripper plane" IK (eqs 96-101).

Written from the geometry alone (not from cpp/src/ik/arm5_plane.cpp): the wrist point
p2 runs over the circle z_t of radius d3 about p_t in the gripper plane pi_t (normal n);
in the arm plane (l_y and p2) the elbow p1 is a point of the circles |p1 - p0| = d1,
|p1 - p2| = d2 (shoulder p0 at (sigma r0, h), sigma = +-1); the wrist axis is the
normal of the plane (p1, p2, p_t), and the gripper plane is pi_t iff that axis lies in
pi_t: ((p2 - p1) x t) . n = 0 with t = (p_t - p2) / d3.

With K = |p2 - p0|^2 (arm-plane coordinates) and rho = the distance of p2 from l_y,
N = K rho ((p2 - p1) x t) . n is polynomial in (cos phi, sin phi, rho, sqrt(w)) where w
= d1^2 K - (K + d1^2 - d2^2)^2 / 4 (= K times the squared half chord); the product of
the two elbows' N (conjugate for w < 0) and of the two shoulders is a trigonometric
polynomial F(phi).  Its degree is measured here by a DFT of many samples, and its real
roots found by the companion matrix of z^10 F (z = e^{i phi}; 10 the measured degree), whose eigenvalues are
computed for a whole batch of poses at once (numpy.linalg.eigvals on a stack).

Every function takes a batch: targets pt (P, 3), normals n (P, 3), angles phi (P, M).
"""
from __future__ import annotations

import numpy as np

EY = np.array([0.0, 1.0, 0.0])


def plane_basis(n):
    """Unit normals n (P, 3) and two unit vectors e_a, e_b spanning each plane."""
    n = np.asarray(n, float)
    n = n / np.linalg.norm(n, axis=-1, keepdims=True)
    a = np.where((np.abs(n[:, 0]) < 0.9)[:, None], [1.0, 0, 0], [0, 1.0, 0])
    ea = np.cross(n, a)
    ea /= np.linalg.norm(ea, axis=-1, keepdims=True)
    return n, ea, np.cross(n, ea)


def branch_numerators(arm, pt, n, phi):
    """N[sigma, side] (complex, shape (2, 2, P, M)) at the angles phi (P, M), the wrist
    points p2 (P, M, 3) and the elbows p1 (2, 2, P, M, 3) (complex where imaginary)."""
    n, ea, eb = plane_basis(n)
    t = np.cos(phi)[..., None] * ea[:, None, :] + np.sin(phi)[..., None] * eb[:, None, :]
    p2 = pt[:, None, :] + arm.d3 * t
    rho = np.hypot(p2[..., 0], p2[..., 2])
    rho_u = p2 * [1.0, 0.0, 1.0]  # rho times the unit u of the arm plane
    wn = np.einsum("pmk,pk->pm", np.cross(rho_u, t), n)   # ((rho u) x t) . n
    yn = np.einsum("pmk,pk->pm", np.cross(EY, t), n)      # (e_y x t) . n
    d1, d2 = arm.d1, arm.d2
    N = np.zeros((2, 2) + phi.shape, complex)
    P1 = np.zeros((2, 2) + phi.shape + (3,), complex)
    for i, sigma in enumerate((1.0, -1.0)):
        Ds, Dy = rho - sigma * arm.r0, p2[..., 1] - arm.h  # D = p2 - p0 in (u, y)
        K = Ds * Ds + Dy * Dy
        P = 0.5 * (K - d1 * d1 + d2 * d2)  # p2 - p1 = (P D -+ sqrt(w) D_perp) / K
        w = d1 * d1 * K - 0.25 * (K + d1 * d1 - d2 * d2) ** 2
        sw = np.sqrt(w.astype(complex))
        for j, sg in enumerate((1.0, -1.0)):
            fs = P * Ds + sg * sw * Dy  # D_perp = (-Dy, Ds)
            fy = P * Dy - sg * sw * Ds
            # rho K (p2 - p1) = fs (rho u) + fy rho e_y, crossed with t, dotted with n
            N[i, j] = fs * wn + fy * rho * yn
            P1[i, j] = p2 - (fs[..., None] * rho_u / rho[..., None] + fy[..., None] * EY) / K[..., None]
    return N, p2, P1


def condition(arm, pt, n, phi):
    """F(phi) = product over shoulders and elbows of N (real up to rounding), (P, M)."""
    N, _, _ = branch_numerators(arm, pt, n, phi)
    return np.prod(N.reshape((4,) + phi.shape), axis=0).real


def _grid(count, samples):
    return np.broadcast_to(2 * np.pi * np.arange(samples) / samples, (count, samples))


def fourier(arm, pt, n, samples=256):
    """|c_k| of F (P, k = 0 .. samples/2) and the size sum_k |c_k| (P,)."""
    c = np.fft.rfft(condition(arm, pt, n, _grid(len(pt), samples)), axis=-1) / samples
    c[:, 1:] *= 2.0
    mag = np.abs(c)
    return mag, mag.sum(axis=-1)


def real_roots(arm, pt, n, degree=10, samples=64, unit_tol=1e-5):
    """Angles of the roots of F on the unit circle: eigenvalues of the companion
    matrices of z^degree F(z) (batched), those within unit_tol of |z| = 1.  `degree` is
    F's measured degree (10; fourier() and the tests check that the coefficients above it
    are at rounding level, `excess` below): a companion matrix of the bound 12 would lead
    with rounding-level coefficients and scatter close roots off the circle.  Returns the
    pose index and the angle of every root (two flat arrays) and, per pose, the largest
    |c_k| above `degree` relative to sum |c_k| (the excess)."""
    c = np.fft.fft(condition(arm, pt, n, _grid(len(pt), samples)), axis=-1) / samples
    k_all = np.arange(-(samples // 2) + 1, samples // 2)
    mag = np.abs(c[:, k_all % samples])
    excess = mag[:, np.abs(k_all) > degree].max(axis=1) / mag.sum(axis=1)
    coeffs = c[:, np.arange(degree, -degree - 1, -1) % samples]  # z^degree .. z^-degree
    m = 2 * degree
    comp = np.zeros((len(pt), m, m), complex)
    comp[:, 0, :] = -coeffs[:, 1:] / coeffs[:, :1]
    comp[:, np.arange(1, m), np.arange(m - 1)] = 1.0
    z = np.linalg.eigvals(comp)
    pose, k = np.nonzero(np.abs(np.abs(z) - 1.0) < unit_tol)
    return pose, np.angle(z[pose, k]), excess


def expected_branches(arm, pt, n, pose, roots, window=1e-5, steps=40):
    """For every root angle: the (sigma, side) whose real numerator changes sign within
    `window` rad of it, refined by bisection (all at once).  Returns the pose index, the
    wrist point p2 (R, 3) and the elbow p1 (R, 3) of every such branch."""
    lo, hi = roots - window, roots + window
    N, _, _ = branch_numerators(arm, pt[pose], n[pose], np.stack([lo, hi], axis=1))
    real = (np.abs(N.imag) <= 1e-9 * np.abs(N)).all(axis=-1)
    change = real & ((N[..., 0].real < 0) != (N[..., 1].real < 0))
    i, j, r = np.nonzero(change)
    x0, x1, f0 = lo[r], hi[r], N[i, j, r, 0].real
    P, nn = pt[pose[r]], n[pose[r]]
    for _ in range(steps):
        xm = 0.5 * (x0 + x1)
        Nm, _, _ = branch_numerators(arm, P, nn, xm[:, None])
        fm = Nm[i, j, np.arange(len(r)), 0].real
        same = (fm < 0) == (f0 < 0)
        x0, f0, x1 = np.where(same, xm, x0), np.where(same, fm, f0), np.where(same, x1, xm)
    _, p2, P1 = branch_numerators(arm, P, nn, (0.5 * (x0 + x1))[:, None])
    return pose[r], p2[:, 0], P1[i, j, np.arange(len(r)), 0].real


def _library(arm, pt, n):
    """The library's branches: per pose the joint vectors and their (p1, p2)."""
    out = []
    for p, nv in zip(pt, n):
        r = arm.ik(p, plane=nv)
        pts = np.array([arm.joint_points(q) for q in r.solutions]).reshape(-1, 4, 3)
        out.append((np.asarray(r.solutions).reshape(-1, 5), pts[:, 1], pts[:, 2]))
    return out


def check_poses(arm, pt, n, q_true=None, tol_rel=1e-6):
    """Compare the library's branches with the oracle's at a batch of targets.  Returns
    a dict of counts: expected (the oracle's distinct branches), missed (those the library
    lacks: no returned branch with that wrist point and elbow within tol_rel * arm size),
    wrong (returned branches whose fk misses the target or the plane), returned,
    original_missed (q_true (P, 5) not among the returned joint vectors) and
    degree_above_10 (poses whose F has a coefficient above degree 10 beyond 1e-12 of
    sum |c_k|: their roots would need the bound 12), and the indices
    of the poses with a miss or a wrong branch."""
    L = arm.d0 + arm.d1 + arm.d2 + arm.d3
    nn = n / np.linalg.norm(n, axis=1, keepdims=True)
    lib = _library(arm, pt, n)
    pose, roots, excess = real_roots(arm, pt, n)
    ep, e2, e1 = expected_branches(arm, pt, n, pose, roots)
    counts = dict(poses=len(pt), expected=0, missed=0, wrong=0, returned=0, original_missed=0,
                  degree_above_10=int((excess > 1e-12).sum()))
    bad = set()
    order = np.argsort(ep, kind="stable")
    starts = np.searchsorted(ep[order], np.arange(len(pt) + 1))
    for k, (qs, g1, g2) in enumerate(lib):
        counts["returned"] += len(qs)
        if len(qs):
            T = arm.fk(qs).reshape(-1, 4, 4)
            off = np.linalg.norm(T[:, :3, 3] - pt[k], axis=1) > 1e-9 * L
            tilt = np.abs(np.abs(T[:, :3, 0] @ nn[k]) - 1.0) > 1e-9
            counts["wrong"] += int((off | tilt).sum())
            bad |= {k} if (off | tilt).any() else set()
        if q_true is not None:
            d = np.abs(np.angle(np.exp(1j * (qs - q_true[k])))).max(axis=1, initial=0) if len(qs) else [np.inf]
            if not (np.min(d) < 1e-6):
                counts["original_missed"] += 1
                bad.add(k)
        idx = order[starts[k]:starts[k + 1]]
        seen = []
        for p2, p1 in zip(e2[idx], e1[idx]):
            if any(np.linalg.norm(p2 - s2) < tol_rel * L and np.linalg.norm(p1 - s1) < tol_rel * L for s2, s1 in seen):
                continue  # the same branch found from two roots
            seen.append((p2, p1))
            if not ((np.linalg.norm(g2 - p2, axis=1) < tol_rel * L) & (np.linalg.norm(g1 - p1, axis=1) < tol_rel * L)).any():
                counts["missed"] += 1
                bad.add(k)
        counts["expected"] += len(seen)
    counts["bad_poses"] = sorted(bad)
    return counts


def random_targets(arm, count, rng):
    """Targets reached by a random joint vector: p_t, the gripper-plane normal (x column)
    and the joint vector (count, 5)."""
    q = rng.uniform(-np.pi, np.pi, (count, 5))
    T = arm.fk(q)
    return T[:, :3, 3], T[:, :3, 0], q
