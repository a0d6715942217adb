"""cgakin.ik.for_chain on URDFs: example-robot-data's UR3, UR5 and UR10, an iiwa 14 from
its DH table and a KUKA KR 6 R700 in ROS-Industrial's layout (data/robots/).  The family
and its published parameters are recognised; ik(fk(q)) holds q for 20 000 random q per
arm; every answer reproduces the pose in the chain's fk and in Pinocchio's; the Panda and
other chains are refused with the reason.  The oracles are required: a missing one fails."""
import pickle
from pathlib import Path

import numpy as np
import pytest

from cgakin.ik import ChainIk, OpwArm, SrsArm, UrArm, for_chain
from cgakin.kinematics import Chain
from test_ik_ur import _gap
from test_kinematics import _erd_path

ROBOTS = Path(__file__).resolve().parents[2] / "data" / "robots"
# name: (URDF, tip, family, the published parameters the recognition must find)
ARMS = {
    "ur3": ("erd:ur_description/urdf/ur3_robot.urdf", "ee_link", "ur", UrArm.preset("ur3").parameters),
    "ur5": ("erd:ur_description/urdf/ur5_robot.urdf", "ee_link", "ur", UrArm.preset("ur5").parameters),
    "ur10": ("erd:ur_description/urdf/ur10_robot.urdf", "ee_link", "ur", UrArm.preset("ur10").parameters),
    "iiwa14": (str(ROBOTS / "iiwa14_dh.urdf"), "iiwa_link_ee", "srs", SrsArm.preset("iiwa14").parameters),
    "kr6": (str(ROBOTS / "kuka_kr6_r700.urdf"), "tool0", "opw", OpwArm.preset("kuka_kr6_r700").parameters),
}


def _path(spec):
    if spec.startswith("erd:"):
        p = _erd_path(spec[4:])
        assert p is not None, f"example-robot-data's {spec[4:]} not found"
        return str(p)
    return spec


@pytest.mark.parametrize("name", sorted(ARMS))
def test_for_chain_recognises_the_arm_and_its_answers_reproduce_the_urdf(name):
    import pinocchio as pin

    path, tip, family, published = ARMS[name]
    chain = Chain.from_urdf(_path(path), tip=tip)
    fit = for_chain(chain)
    assert isinstance(fit, ChainIk) and fit.family == family and fit.mismatch < 1e-12
    for k, v in published.items():
        assert abs(fit.solver.parameters[k] - v) < 1e-12, (k, fit.solver.parameters)
    rng = np.random.default_rng(9)
    lo, hi = np.asarray(chain.lower), np.asarray(chain.upper)
    Q = rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi), (20000, chain.dof))
    T = chain.fk_batch(Q)
    psi = fit.solver.arm_angle(Q * fit.signs + fit.offsets) if family == "srs" else None
    b = fit.ik_batch(T, psi)
    gaps = np.abs(np.angle(np.exp(1j * (b.solutions - Q[:, None, :])))).max(axis=2)
    assert np.all(np.nanmin(np.where(b.valid, gaps, np.inf), axis=1) < 1e-7)  # q is among the answers
    assert np.all(b.within_limits[np.arange(20000), np.argmin(np.where(b.valid, gaps, np.inf), axis=1)])
    model = pin.buildModelFromUrdf(_path(path))
    data = model.createData()
    fid = model.getFrameId(tip)
    for i in range(0, 20000, 40):
        for s in b.solutions[i][b.valid[i]]:
            pin.framesForwardKinematics(model, data, s)
            np.testing.assert_allclose(data.oMf[fid].homogeneous, T[i], atol=1e-10)
            np.testing.assert_allclose(chain.fk(s), T[i], atol=1e-10)
    one = fit.ik(T[0], None if psi is None else psi[0])
    assert min(_gap(Q[0], s) for s in one.solutions) < 1e-7
    again = pickle.loads(pickle.dumps(fit))
    np.testing.assert_array_equal(again.ik(T[0], None if psi is None else psi[0]).solutions, one.solutions)


def test_for_chain_says_why_no_family_fits():
    panda = Chain.from_urdf(_path("erd:panda_description/urdf/panda.urdf"), tip="panda_link8")
    with pytest.raises(ValueError, match="axes 3 and 4 do not meet"):
        for_chain(panda)
    with pytest.raises(ValueError, match="6 or 7 revolute"):
        for_chain(Chain.from_dh([[0.3, 0, 0, 0], [0.2, 0, 0, 0]]))
    # A UR5 whose axis 3 is tilted by 1e-4 rad (a calibrated arm): not of the family at 1e-9.
    ur = UrArm.preset("ur5")
    lines = ur.chain().home_lines
    from cgakin.geometry import decompose, line

    d = decompose(lines[2])
    tilt = np.array(d.direction) + np.array([0.0, 0.0, 1e-4])
    bent = Chain.from_lines(list(lines[:2]) + [line(np.array(d.location), tilt / np.linalg.norm(tilt))] +
                            list(lines[3:]), tip=ur.chain().home_pose)
    with pytest.raises(ValueError, match="ur: axes 2 and 3 are not parallel"):
        for_chain(bent)
    with pytest.raises(ValueError):
        for_chain(ur.chain(), tol=float("nan"))
    fit = for_chain(ur.chain())
    with pytest.raises(ValueError):
        fit.ik(np.eye(3))
    with pytest.raises(ValueError):
        fit.ik(np.eye(4), psi=0.3)  # a UR arm has no arm angle


def _perturbed(chain, rng, eps):
    """The chain with every home axis moved by ~eps (m) and turned by ~eps (rad): a calibrated arm."""
    from cgakin.geometry import decompose, line

    lines = []
    for L in chain.home_lines:
        d = decompose(L)
        u = np.array(d.direction) + rng.normal(0, eps, 3)
        lines.append(line(np.array(d.location) + rng.normal(0, eps, 3), u / np.linalg.norm(u)))
    return Chain.from_lines(lines, tip=chain.home_pose, lower=chain.lower, upper=chain.upper)


@pytest.mark.parametrize("name", ["ur5", "iiwa14"])
def test_a_calibrated_arm_near_the_family_is_fitted_and_polished(name):
    """Axes moved and turned by ~2e-4: refused at the default tol (a URDF's exactness), fitted
    at tol=1e-2 with a mismatch and departures that say how far from the family the arm is;
    200 random q: every answer reaches the pose on the exact chain to 1e-12 (m, rad), q is
    found in >= 99 % (the misses: a folded elbow or a straight wrist, where the closed form's
    representative is not q's), and the batch is the single call."""
    arm = UrArm.preset("ur5") if name == "ur5" else SrsArm.preset("iiwa14")
    rng = np.random.default_rng(1)
    chain = _perturbed(arm.chain(), rng, 2e-4)
    with pytest.raises(ValueError, match="do not meet|not parallel"):
        for_chain(chain)
    fit = for_chain(chain, tol=1e-2)
    assert fit.polished and 1e-5 < fit.mismatch < 1e-2
    assert 1e-5 < max(fit.departures.values()) < 1e-3
    found, Q, T = 0, rng.uniform(-np.pi, np.pi, (200, chain.dof)), []
    for q in Q:
        T.append(chain.fk(q))
        psi = fit.solver.arm_angle(fit.signs * q + fit.offsets) if fit.family == "srs" else None
        r = fit.ik(T[-1], psi)
        for s in r.solutions:
            np.testing.assert_allclose(chain.fk(s), T[-1], atol=1e-12)
        found += len(r) > 0 and min(_gap(q, s) for s in r.solutions) < 1e-6
    assert found >= 198
    psi = fit.solver.arm_angle(fit.signs * Q[:20] + fit.offsets) if fit.family == "srs" else None
    b = fit.ik_batch(np.array(T[:20]), psi)
    for i in range(20):
        r = fit.ik(T[i], None if psi is None else psi[i])
        got = b.solutions[i][b.valid[i]]
        assert len(got) + b.extra[i] == len(r) and all(min(_gap(x, s) for s in r.solutions) < 1e-12 for x in got)
