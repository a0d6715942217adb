"""The polish of cgakin.ik.for_chain for a chain close to, but not of, a closed-form family
(a calibrated arm): each closed-form branch of the fitted model is a seed of Gauss-Newton on
the exact chain, as FittedArm5 does for the 5-DOF arm.  Used by :class:`cgakin.ik.ChainIk`."""
from __future__ import annotations

import numpy as np

#: Gauss-Newton steps per seed; a seed a mismatch of 1e-3 away converges in 3 or 4.
STEPS = 12
#: An answer is kept when its pose error (rotation in rad, translation / size) is below this.
ACCEPT = 1e-10
#: Two polished answers closer than this (rad, every joint) are one.
SAME = 1e-7


def _rotation_error(R):
    """The rotation vector of R (3,3) (the axis times the angle), accurate near the identity."""
    v = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s, c = np.linalg.norm(v), 0.5 * (np.trace(R) - 1.0)
    theta = np.arctan2(s, c)
    return v * (theta / s) if s > 1e-300 else v


def pose_error(chain, q, T, size):
    """(error 6-vector [dp; w], its size: max(|dp| / size, |w|)) of the chain's tip at q against T."""
    A = chain.fk(q)
    dp = T[:3, 3] - A[:3, 3]
    w = _rotation_error(T[:3, :3] @ A[:3, :3].T)
    return np.r_[dp, w], max(np.linalg.norm(dp) / size, np.linalg.norm(w))


def polish(chain, T, seeds, size, extra=None):
    """Gauss-Newton on the exact chain from each seed (k, dof) to the pose T (4,4):
    (q (k, dof), converged (k,)).  The Jacobian's rows are [linear; angular] at the tip in
    world axes, so a step solves J dq = [dp; w] in least squares.  ``extra``: for a
    redundant arm, a function g(q) whose zero the answer must also keep (the arm angle of
    the fitted model minus the requested one), appended as a 7th row with its gradient by
    central differences; without it the step is the minimum-norm one."""
    Q = np.array(seeds, float, copy=True)
    ok = np.zeros(len(Q), bool)
    for k in range(len(Q)):
        q = Q[k]
        for _ in range(STEPS):
            e, g = pose_error(chain, q, T, size)
            J = chain.jacobian(q)
            if extra is not None:
                h = 1e-7
                grad = [(extra(q + h * u) - extra(q - h * u)) / (2 * h) for u in np.eye(len(q))]
                e, J = np.r_[e, -extra(q)], np.vstack([J, grad])
                g = max(g, abs(e[-1]))
            if g <= ACCEPT * 1e-3:
                break
            q = q + np.linalg.lstsq(J, e, rcond=None)[0]
        Q[k] = q
        ok[k] = pose_error(chain, q, T, size)[1] <= ACCEPT
    return Q, ok


def distinct(Q, keep):
    """keep with the later duplicates (SAME) of an earlier kept answer removed."""
    keep = keep.copy()
    for i in range(len(Q)):
        if not keep[i]:
            continue
        for j in range(i + 1, len(Q)):
            if keep[j] and np.abs(np.angle(np.exp(1j * (Q[j] - Q[i])))).max() < SAME:
                keep[j] = False
    return keep
