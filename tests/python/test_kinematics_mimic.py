"""URDF mimic joints against Pinocchio's own mimic support (``mimic=True``).

Every example-robot-data URDF with a ``<mimic>`` joint: for each mimic joint,
the chain from the root to that joint's child link (so the mimic is on the
path) is compared with Pinocchio's model built with ``mimic=True``: tip pose
and LOCAL_WORLD_ALIGNED frame Jacobian (the master's column sums its mimics'
contributions times the multiplier), single and batch calls, and numerical IK
checked by the FK of its answer.  Where Pinocchio's mimic=True rejects a file
(alex_psyonic_hands: a mimic whose master is outside its tree), the oracle is
Pinocchio's model with the mimic joints independent, set to
multiplier * q + offset, and the columns summed.  The oracle test fails when Pinocchio or
example-robot-data is missing.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from cgakin.kinematics import Chain


def _robots_dir():
    for p in sys.path:
        cand = Path(p) / "cmeel.prefix/share/example-robot-data/robots"
        if cand.exists():
            return cand
    try:
        import example_robot_data as erd

        return Path(erd.getModelPath("panda_description/urdf/panda.urdf")) / ".."
    except Exception:
        return None


ROOT = _robots_dir()
MIMIC_URDFS = sorted(str(p.relative_to(ROOT)) for p in ROOT.rglob("*.urdf") if "<mimic" in p.read_text()) if ROOT else []
# The robots the issue names; each must be among the URDFs with mimic joints.
NAMED = ["panda_description/urdf/panda.urdf", "baxter_description/urdf/baxter.urdf",
         "pr2_description/urdf/pr2.urdf", "talos_data/robots/talos_full_v2.urdf",
         "tiago_pro_description/robots/tiago_pro.urdf", "romeo_description/urdf/romeo.urdf"]


def test_oracle_and_robots_present():
    import pinocchio  # noqa: F401  (the oracle: fails, not skips, when missing)

    assert ROOT is not None, "example-robot-data not found (pip install example-robot-data)"
    for rel in NAMED:
        assert rel in MIMIC_URDFS, rel
    assert len(MIMIC_URDFS) >= 8


def _mimic_tips(path, limit=4):
    """Child links of the mimic joints (at most `limit`, spread over the file)."""
    root = ET.parse(path).getroot()
    tips = [j.find("child").get("link") for j in root.findall("joint")
            if j.find("mimic") is not None and j.get("type") != "fixed"]
    if len(tips) > limit:
        tips = [tips[i] for i in np.linspace(0, len(tips) - 1, limit).astype(int)]
    return tips


def _random_q(chain, rng, n):
    lo = np.where(np.isfinite(chain.lower), chain.lower, -np.pi)
    hi = np.where(np.isfinite(chain.upper), chain.upper, np.pi)
    return rng.uniform(lo, hi, size=(n, chain.dof))


def _set(qp, jm, value):
    """Joint value into Pinocchio's q: a continuous joint (nq = 2) stores (cos, sin)."""
    if jm.nq == 2:
        qp[jm.idx_q], qp[jm.idx_q + 1] = np.cos(value), np.sin(value)
    else:
        assert jm.nq == 1
        qp[jm.idx_q] = value


def _pin_mimic(pin, model, chain):
    """q -> (pin q, columns): Pinocchio's mimic model (the variables at the masters' idx_q)."""
    jids = [model.getJointId(n) for n in chain.joint_names]
    assert all(j < model.njoints for j in jids), chain.joint_names
    jms = [model.joints[j] for j in jids]
    idx_v = [jm.idx_v for jm in jms]

    def at(q):
        qp = pin.neutral(model)
        for jm, v in zip(jms, q):
            _set(qp, jm, v)
        return qp, lambda J: J[:, idx_v]
    return at


def _pin_expanded(pin, model, chain):
    """The fallback oracle where Pinocchio's mimic=True does not load the file: the model
    with every joint independent, each axis set to multiplier q[k] + offset, and the
    variable's column the sum of its axes' columns times their multipliers."""
    axes = [(model.joints[model.getJointId(name)], k, m, o) for (name, k, m, o) in chain.mimic]

    def at(q):
        qp = pin.neutral(model)
        for jm, k, m, o in axes:
            _set(qp, jm, m * q[k] + o)

        def cols(J):
            out = np.zeros((6, chain.dof))
            for jm, k, m, _ in axes:
                out[:, k] += m * J[:, jm.idx_v]
            return out
        return qp, cols
    return at


@pytest.mark.parametrize("rel", MIMIC_URDFS or ["<missing>"])
def test_mimic_chains_match_pinocchio(rel, rng):
    import pinocchio as pin

    assert ROOT is not None, "example-robot-data not found"
    path = str(ROOT / rel)
    try:
        model, oracle = pin.buildModelFromUrdf(path, mimic=True), _pin_mimic
    except ValueError:  # e.g. "The parent joint of the mimic joint is not in the kinematic tree"
        model, oracle = pin.buildModelFromUrdf(path), _pin_expanded
    data = model.createData()
    declared = {j.get("name") for j in ET.parse(path).getroot().findall("joint")}

    def load(tip):
        try:
            return Chain.from_urdf(path, tip=tip)
        except ValueError as e:
            # alex_psyonic_hands: <mimic joint='index_q1'> where the file declares only
            # Left_index_q1 -- rejected, as Pinocchio's mimic=True rejects the file.
            master = str(e).split("mimics joint '")[1].split("'")[0]
            assert oracle is _pin_expanded and master not in declared, str(e)
            return None

    load("")  # the default (longest) chain
    for tip in _mimic_tips(path):  # none when every mimic joint is fixed (talos_reduced)
        chain = load(tip)
        if chain is None:
            continue
        # a mimic joint is on the path: an axis named other than the variable driving it
        assert any(name != chain.joint_names[k] for (name, k, _, _) in chain.mimic), (rel, tip)
        at = oracle(pin, model, chain)
        fid = model.getFrameId(tip)
        Q = _random_q(chain, rng, 20)
        T_batch, J_batch = chain.fk_batch(Q), chain.jacobian_batch(Q)
        for i, q in enumerate(Q):
            qp, cols = at(q)
            pin.framesForwardKinematics(model, data, qp)
            T_ref = data.oMf[fid].homogeneous
            J_ref = cols(pin.computeFrameJacobian(model, data, qp, fid, pin.LOCAL_WORLD_ALIGNED))
            np.testing.assert_allclose(chain.fk(q), T_ref, rtol=0, atol=1e-10, err_msg=f"{rel} {tip}")
            np.testing.assert_allclose(chain.jacobian(q), J_ref, rtol=0, atol=1e-10, err_msg=f"{rel} {tip}")
            np.testing.assert_allclose(T_batch[i], T_ref, rtol=0, atol=1e-10)
            np.testing.assert_allclose(J_batch[i], J_ref, rtol=0, atol=1e-10)


def test_panda_finger_mimic_ik_and_joint_count(rng):
    """Panda to its right finger: 8 variables (7 arm + finger_joint1), 8 axes; the
    right finger follows the left one (multiplier 1); IK answers checked by FK."""
    assert ROOT is not None, "example-robot-data not found"
    chain = Chain.from_urdf(str(ROOT / "panda_description/urdf/panda.urdf"), tip="panda_rightfinger")
    assert chain.dof == 8 and chain.n_axes == 8  # finger_joint1 is off the path: a variable, not an axis
    assert chain.joint_names[-1] == "panda_finger_joint1"
    name, k, m, o = chain.mimic[-1]
    assert (name, k, m, o) == ("panda_finger_joint2", 7, 1.0, 0.0)
    for q in _random_q(chain, rng, 3):
        T = chain.fk(q)
        r = chain.ik(T, position_only=True)
        assert r.converged
        np.testing.assert_allclose(chain.fk(r.q)[:3, 3], T[:3, 3], atol=1e-6)
