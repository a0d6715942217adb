"""Certification of the position + gripper plane IK (eqs 96-101).

The library isolates the real roots of the trigonometric polynomial F(phi) from 32
samples, which is exact iff F's degree is at most 15; cpp/src/ik/arm5_plane.cpp derives
the bound 12.  Here, with the independent oracle of _plane_oracle.py (written from the
geometry, not from the library's code):

* the degree: F sampled at 256 points (> 2 x 128) over random poses, in metres and in
  millimetres, has DFT coefficients above degree 12 (the bound the library uses) and
  above 10 (the degree observed) at rounding level;
* no branch is missed: every real root of F, found by the companion matrix of
  z^10 F(z) (batched eigenvalues; 10 the degree measured above, and checked per pose),
  whose elbow is real is a branch the library returns (same wrist point and elbow),
  every returned branch reaches the target (fk), and the joint vector that made the
  target is among the returned ones.
  bench/certify_plane.py runs the same over more poses (result in docs/reliability.md).
"""
from __future__ import annotations

import numpy as np
import pytest

import cgakin as cg

from _plane_oracle import check_poses, expected_branches, fourier, random_targets, real_roots

ROUNDING = 1e-14  # relative to sum |c_k|: the DFT of a degree <= 10 polynomial beyond 10


@pytest.mark.parametrize("unit", [1.0, 1000.0])
def test_condition_degree_is_at_most_ten(unit):
    arm = cg.Arm5(0.125 * unit, 0.10 * unit, 0.20 * unit, 0.15 * unit, 0.08 * unit)
    rng = np.random.default_rng(96)
    pts, ns, _ = random_targets(arm, 200, rng)
    # and targets not reached by construction (most without solutions): the degree is a
    # property of F for every target
    pts = np.vstack([pts, rng.uniform(-0.6, 0.6, (200, 3)) * unit])
    ns = np.vstack([ns, rng.normal(size=(200, 3))])
    mag, S = fourier(arm, pts, ns, samples=256)
    worst = (mag / S[:, None]).max(axis=0)
    assert worst[13:].max() < ROUNDING  # the proven bound 12
    assert worst[11:].max() < ROUNDING  # in fact 10
    assert worst[10] > 1e-6             # and 10 is reached


@pytest.mark.parametrize("unit", [1.0, 1000.0])
def test_no_branch_missed_against_companion_roots(unit):
    """A fixed-seed sample of 2000 poses per unit (seconds); bench/certify_plane.py runs
    100 000 (docs/reliability.md)."""
    arm = cg.Arm5(0.125 * unit, 0.10 * unit, 0.20 * unit, 0.15 * unit, 0.08 * unit)
    rng = np.random.default_rng(97)
    pts, ns, qs = random_targets(arm, 2000, rng)
    c = check_poses(arm, pts, ns, qs)
    assert c["degree_above_10"] == 0
    assert c["wrong"] == 0, c["bad_poses"][:10]
    assert c["original_missed"] == 0, c["bad_poses"][:10]
    assert c["missed"] == 0, f"{c['missed']} of {c['expected']} branches missed at poses {c['bad_poses'][:10]}"
    assert c["expected"] > 2 * len(pts)  # more than the original q per pose on average
    assert c["returned"] >= c["expected"]


def test_oracle_finds_the_branch_of_the_joint_vector_that_made_the_target():
    """The oracle is not vacuous: at a pose reached by q, its branches include q's own
    wrist point and elbow -- except where q's wrist point is within 1e-2 L of the base
    axis, where F carries a factor rho^4 without a sign change (the library solves for
    theta_1 there, arm5_plane_fallbacks.cpp; check_poses checks that it returns q)."""
    arm = cg.Arm5()
    rng = np.random.default_rng(5)
    pts, ns, qs = random_targets(arm, 200, rng)
    pose, roots, _ = real_roots(arm, pts, ns)
    ep, e2, e1 = expected_branches(arm, pts, ns, pose, roots)
    L = arm.d0 + arm.d1 + arm.d2 + arm.d3
    checked = 0
    for k, q in enumerate(qs):
        J = arm.joint_points(q)
        if np.hypot(J[2, 0], J[2, 2]) < 1e-2 * L:
            continue
        d = np.linalg.norm(e2[ep == k] - J[2], axis=1) + np.linalg.norm(e1[ep == k] - J[1], axis=1)
        assert d.min() < 1e-6 * L, k
        checked += 1
    assert checked > 180
