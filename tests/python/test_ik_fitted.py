"""cgakin.ik.FittedArm5 / FittedPanTilt: a real arm close to the nominal model.

Truths: the perturbed arms are URDF texts written here from the geometry documented in
``cgakin/ik/arm5.hpp`` / ``pan_tilt.hpp`` (not from the models' own ``chain()``); every
converged branch is checked by the chain's own forward kinematics AND by Pinocchio on the
same URDF (the oracle: this file fails, not skips, without it); the configuration q* that
generated a target must be among the converged branches; branch counts are compared with
the nominal arm's at the nominal target (its fk at q*).  Metres and millimetres (the
same random draws: the same angles).

Bad input tried: an arm of another family (shoulder about x), six joints, the head
for the arm and the arm for the head, a tight tolerance, NaN and non-rigid poses,
wrong shapes, a zero direction, a plane of the wrong shape or a zero normal, a plane
given with a pose.
"""
import pickle

import numpy as np
import pytest

import cgakin
from cgakin.ik import Arm5, FittedArm5, FittedPanTilt, PanTilt

PI = np.pi
ARM = dict(d0=0.125, h=0.10, d1=0.20, d2=0.15, d3=0.08)


def _arm_joints(scale=1.0, d0=0.125, h=0.10, d1=0.20, d2=0.15, d3=0.08):
    r0 = np.sqrt(d0 * d0 - h * h)
    # (name, type, xyz, rpy, axis, lower, upper): origins relative to the previous joint frame
    return [["base", "revolute", [0, 0, 0], [0, 0, 0], [0, 1, 0], -PI, PI],
            ["shoulder", "revolute", [r0 * scale, h * scale, 0], [0, 0, 0], [0, 0, -1], -PI / 2, PI / 2],
            ["elbow", "revolute", [0, d1 * scale, 0], [0, 0, 0], [0, 0, -1], -0.75 * PI, 0.75 * PI],
            ["roll", "revolute", [0, 0, 0], [0, 0, 0], [0, 1, 0], -PI, PI],
            ["wrist", "revolute", [0, d2 * scale, 0], [0, 0, 0], [0, 0, -1], -0.75 * PI, 0.75 * PI],
            ["tool", "fixed", [0, d3 * scale, 0], [-PI / 2, 0, 0], [1, 0, 0], 0, 0]]  # x = e1, y = -e3, z = e2


def _head_joints(scale=1.0, h=0.30, d2=0.05):
    return [["pan", "revolute", [0, 0, 0], [0, 0, 0], [0, 1, 0], -PI, PI],
            ["tilt", "revolute", [0, h * scale, 0], [0, 0, 0], [1, 0, 0], -PI / 2, PI / 2],
            ["camera", "fixed", [0, d2 * scale, 0], [0, 0, PI], [1, 0, 0], 0, 0]]  # x = -e1, y = -e2, z = e3


def _perturb(joints, eps, scale, seed):
    g = np.random.default_rng(seed)
    out = []
    for name, kind, xyz, rpy, axis, lo, hi in joints:
        out.append([name, kind, np.add(xyz, eps * scale * g.uniform(-1, 1, 3)), np.add(rpy, eps * g.uniform(-1, 1, 3)),
                    np.add(axis, eps * g.uniform(-1, 1, 3)), lo, hi])
    return out


def _urdf(joints, tip):
    f = lambda v: " ".join(repr(float(x)) for x in v)  # noqa: E731
    s = ['<robot name="fitted">', '<link name="l0"/>']
    for k, (name, kind, xyz, rpy, axis, lo, hi) in enumerate(joints):
        child = tip if k == len(joints) - 1 else f"l{k + 1}"
        s.append(f'<link name="{child}"/>')
        extra = "" if kind == "fixed" else (f'<axis xyz="{f(axis)}"/><limit lower="{lo!r}" upper="{hi!r}" '
                                            'effort="1" velocity="1"/>')
        s.append(f'<joint name="{name}" type="{kind}"><parent link="l{k}"/><child link="{child}"/>'
                 f'<origin xyz="{f(xyz)}" rpy="{f(rpy)}"/>{extra}</joint>')
    return "\n".join(s + ["</robot>"])


def _rot_angle(A, B):
    M = A.T @ B
    v = np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])
    return np.arctan2(0.5 * np.linalg.norm(v), 0.5 * (np.trace(M) - 1))


def _pose_error(T, F, up_to_xy_sign):
    """(position error, rotation angle) of the frame F against T (optionally up to x, y sign)."""
    ang = _rot_angle(T[:3, :3], F[:3, :3])
    if up_to_xy_sign:
        ang = min(ang, _rot_angle(T[:3, :3], F[:3, :3] @ np.diag([-1.0, -1.0, 1.0])))
    return np.linalg.norm(F[:3, 3] - T[:3, 3]), ang


def _wrapped_close(a, b, tol):
    return np.all(np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))) <= tol)


class _Pin:
    """Pinocchio on the same URDF text: the tip frame's pose at q."""

    def __init__(self, xml, tip):
        import pinocchio as pin  # the oracle: a missing Pinocchio fails the test

        self.pin = pin
        self.model = pin.buildModelFromXML(xml)
        self.data = self.model.createData()
        self.fid = self.model.getFrameId(tip, pin.FrameType.BODY)

    def fk(self, q):
        self.pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        return self.data.oMf[self.fid].homogeneous


def test_nominal_arm_chain_and_urdf_fit_to_rounding_and_give_arm5_branches(rng):
    arm = Arm5()
    for fit in (FittedArm5(arm.chain()), FittedArm5.from_urdf_string(_urdf(_arm_joints(), "gripper"))):
        rep = fit.report
        assert rep.names == ["base", "shoulder", "elbow", "roll", "wrist", "tool"]
        assert rep.max_angle < 1e-15 and rep.max_offset < 1e-15
        nom = fit.nominal
        np.testing.assert_allclose([nom.d0, nom.h, nom.d1, nom.d2, nom.d3], list(ARM.values()), rtol=0, atol=1e-15)
        for _ in range(50):
            q = rng.uniform(*arm.limits)
            T = arm.fk(q)
            ref, r = arm.ik(T), fit.ik(T)
            assert r.labels == ref.labels
            np.testing.assert_allclose(r.solutions, ref.solutions, rtol=0, atol=1e-12)
            ref = arm.ik(T[:3, 3], direction=T[:3, 2])
            r = fit.ik(T[:3, 3], T[:3, 2])
            near = [k for k, l in enumerate(ref.labels) if "/near/" in l]
            assert r.labels == [ref.labels[k] for k in near] and not r.lost_labels
            np.testing.assert_allclose(r.solutions, ref.solutions[near], rtol=0, atol=1e-12)


def _tool_line_sigma_min(chain, q, L):
    """Smallest singular value of the tool-line Jacobian (tip velocity / L, the tool axis'
    rate in two directions orthogonal to it) from the chain's frame Jacobian."""
    J, T = chain.jacobian(q), chain.fk(q)
    x, y, z = T[:3, 0], T[:3, 1], T[:3, 2]
    A = np.vstack([J[:3] / L, np.cross(z, x) @ J[3:], np.cross(z, y) @ J[3:]])
    return np.linalg.svd(A, compute_uv=False)[-1]


def _check_arm(fit, xml, scale, rng, tally):
    pin = _Pin(xml, "gripper")
    nom, chain = fit.nominal, fit.chain
    answers = []
    for _ in range(16):
        qs = rng.uniform(*nom.limits)
        T, N = chain.fk(qs), nom.fk(qs)
        np.testing.assert_allclose(pin.fk(qs), T, rtol=0, atol=1e-12 * scale)
        for kind in ("line", "pose"):
            if kind == "pose":
                r, ref = fit.ik(T), nom.ik(N)
            else:
                r = fit.ik(T[:3, 3], T[:3, 2])
                ref = nom.ik(N[:3, 3], direction=N[:3, 2])
                ref.labels = [l for l in ref.labels if "/near/" in l]
            t = tally[kind]
            t["targets"] += 1
            t["nominal"] += len(ref.labels)
            t["converged"] += len(r)
            for s in r.lost_status:
                t[s] += 1
            off = fit.ik(T, extra_seeds=False) if kind == "pose" else fit.ik(T[:3, 3], T[:3, 2], extra_seeds=False)
            assert off.labels == r.labels[:len(off)] and off.lost_labels == r.lost_labels  # the nominal entries
            np.testing.assert_array_equal(off.solutions, r.solutions[:len(off)])
            # q* found on every target: near a singular configuration (its nominal branch lost,
            # reported) from the extra seeds
            if not any(_wrapped_close(q, qs, 1e-8) for q in off.solutions):
                assert _tool_line_sigma_min(chain, qs, fit.report.size) < 0.05 and "lost" in r.lost_status, (kind, r)
                t["only_extra"] += 1
            if not any(_wrapped_close(q, qs, 1e-8) for q in r.solutions):
                t["missed"] += 1
            for a in range(len(r)):  # no solution twice
                assert not any(_wrapped_close(r.solutions[a], r.solutions[b], 1e-7) for b in range(a)), (kind, r)
            for q, pr, orr in zip(r.solutions, r.position_residual, r.orientation_residual):
                for F in (chain.fk(q), pin.fk(q)):
                    dp, ang = _pose_error(T, F, True)
                    if kind == "line":
                        ang = np.arctan2(np.linalg.norm(np.cross(F[:3, 2], T[:3, 2])), F[:3, 2] @ T[:3, 2])
                    assert dp <= 1e-10 * scale and ang <= 1e-10, (kind, dp, ang)
                assert pr <= 1e-10 * scale and orr <= 1e-10
            answers.append(r.solutions)
    return answers


@pytest.mark.parametrize("eps", [1e-4, 1e-3, 1e-2])
def test_perturbed_arm_branches_reach_the_target_on_the_chain_and_in_pinocchio(eps):
    tally = {k: dict(targets=0, nominal=0, converged=0, lost=0, duplicate=0, other_plane=0, missed=0, only_extra=0)
             for k in ("line", "pose")}
    for seed in (1, 2):
        sols = []
        for scale in (1.0, 1000.0):
            xml = _urdf(_perturb(_arm_joints(scale), eps, scale, seed), "gripper")
            fit = FittedArm5.from_urdf_string(xml)
            assert 0.1 * eps < fit.report.max_angle < 10 * eps
            assert fit.report.max_offset < 10 * eps * scale
            sols.append((fit.report, _check_arm(fit, xml, scale, np.random.default_rng(seed), tally)))
        (rm, am), (rmm, amm) = sols
        np.testing.assert_allclose(rm.angle, rmm.angle, rtol=0, atol=1e-12)  # millimetres: the same angles
        np.testing.assert_allclose(rm.offset * 1000, rmm.offset, rtol=0, atol=1e-9)
        assert [len(a) for a in am] == [len(a) for a in amm]
        for a, b in zip(am, amm):
            assert _wrapped_close(a, b, 1e-9)
    line, pose = tally["line"], tally["pose"]
    print(eps, tally)
    # a tool line (5 equations, 5 joints) keeps the nominal count up to the lost branches
    # (reported); a pose has q* (and exact twins only); q* on every target
    assert line["converged"] >= 0.9 * line["nominal"], line
    assert pose["converged"] >= pose["targets"], pose
    assert line["missed"] == 0 and pose["missed"] == 0, tally


def test_nominal_arm_chain_gives_arm5_plane_and_position_branches(rng):
    arm = Arm5()
    fit = FittedArm5(arm.chain())
    for _ in range(30):
        T = arm.fk(rng.uniform(*arm.limits))
        ref, r = arm.ik(T[:3, 3], plane=T[:3, 0]), fit.ik(T[:3, 3], plane=T[:3, 0])
        strip = lambda labels: [l.split("#")[0] for l in labels]  # noqa: E731  (root numbers may differ at 1e-16)
        assert strip(r.labels) == strip(ref.labels) and not r.lost_labels
        assert _wrapped_close(r.solutions, ref.solutions, 1e-9)
        ref, r = arm.ik(T[:3, 3]), fit.ik(T[:3, 3])
        assert r.labels == ref.labels and not r.lost_labels
        assert _wrapped_close(r.solutions, ref.solutions, 1e-12)  # +-pi wrap
        ref = arm.ik(T[:3, 3], plane=T[:3, 0], direction=T[:3, 2])
        r = fit.ik(T[:3, 3], T[:3, 2], plane=T[:3, 0])
        assert sorted(r.labels) == sorted(ref.labels)


def _plane_sigma_min(chain, q, n, L):
    """Smallest singular value of the position + plane Jacobian (tip velocity / L, the rates
    of z . n and y . n) from the chain's frame Jacobian."""
    J, T = chain.jacobian(q), chain.fk(q)
    A = np.vstack([J[:3] / L, np.cross(T[:3, 2], n) @ J[3:], np.cross(T[:3, 1], n) @ J[3:]])
    return np.linalg.svd(A, compute_uv=False)[-1]


@pytest.mark.parametrize("eps", [1e-4, 1e-3, 1e-2])
def test_perturbed_arm_plane_and_position_targets_on_the_chain_and_in_pinocchio(eps):
    t = dict(targets=0, nominal=0, converged=0, pos_nominal=0, pos_converged=0)
    for seed in (1, 2):
        sols = []
        for scale in (1.0, 1000.0):
            xml = _urdf(_perturb(_arm_joints(scale), eps, scale, seed), "gripper")
            fit, pin = FittedArm5.from_urdf_string(xml), _Pin(xml, "gripper")
            nom, chain, rng, out = fit.nominal, fit.chain, np.random.default_rng(seed), []
            for _ in range(12):
                qs = rng.uniform(*nom.limits)
                T, N = chain.fk(qs), nom.fk(qs)
                p, n = T[:3, 3], T[:3, 0]
                r, n_ref = fit.ik(p, plane=n), len(nom.ik(N[:3, 3], plane=N[:3, 0]).labels)
                t["targets"] += 1
                t["nominal"] += n_ref
                t["converged"] += len(r)
                # q* found on every target, also near a fold of the (96-101) condition where the
                # nominal root pair at the real target is complex (found from the extra seeds)
                assert any(_wrapped_close(q, qs, 1e-8) for q in r.solutions), (
                    _plane_sigma_min(chain, qs, n, fit.report.size), r)
                for a in range(len(r)):  # no solution twice
                    assert not any(_wrapped_close(r.solutions[a], r.solutions[b], 1e-7) for b in range(a))
                for q in r.solutions:
                    for F in (chain.fk(q), pin.fk(q)):
                        x = F[:3, 0]
                        assert np.linalg.norm(F[:3, 3] - p) <= 1e-10 * scale
                        assert np.arctan2(np.linalg.norm(np.cross(x, n)), abs(x @ n)) <= 1e-10
                        assert abs(F[:3, 2] @ n) <= 1e-10  # the tool direction lies in the plane
                rp = fit.ik(p)
                t["pos_nominal"] += rp.nominal_count
                t["pos_converged"] += len(rp)
                for q in rp.solutions:
                    for F in (chain.fk(q), pin.fk(q)):
                        assert np.linalg.norm(F[:3, 3] - p) <= 1e-10 * scale
                out += [r.solutions, rp.solutions]
            sols.append(out)
        assert [len(a) for a in sols[0]] == [len(a) for a in sols[1]]  # millimetres: the same angles
        for a, b in zip(*sols):
            assert _wrapped_close(a, b, 1e-9)
    print(eps, t)
    assert t["converged"] >= 0.9 * t["nominal"], t
    assert t["pos_converged"] >= 0.95 * t["pos_nominal"], t


def test_z_up_urdf_fits_with_its_base_pose_and_agrees_with_pinocchio(rng):
    B = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])  # columns e1, e3, -e2
    for scale in (1.0, 1000.0):
        j = _arm_joints(scale)
        j[0][3] = [PI / 2, 0, 0]  # the first joint frame turned e2 -> e3: a z-up URDF
        xml = _urdf(j, "gripper")
        with pytest.raises(ValueError, match="not of the Arm5 family"):
            FittedArm5.from_urdf_string(xml)
        fit, pin = FittedArm5.from_urdf_string(xml, base_pose=B), _Pin(xml, "gripper")
        assert fit.report.max_angle < 1e-15 and fit.report.max_offset < 1e-15 * scale
        arm = Arm5(**{k: v * scale for k, v in ARM.items()})
        for _ in range(10):
            q = rng.uniform(-1.5, 1.5, 5)
            np.testing.assert_allclose(B @ fit.fk(q), pin.fk(q), rtol=0, atol=1e-12 * scale)
            np.testing.assert_allclose(fit.fk(q), arm.fk(q), rtol=0, atol=1e-12 * scale)
            r = fit.ik(fit.fk(q))
            assert any(_wrapped_close(s, q, 1e-8) for s in r.solutions)
        pickle.loads(pickle.dumps(fit)).fk(q)  # the re-expressed chain pickles
    with pytest.raises(ValueError, match=r"base_pose: expected shape \(4,4\)"):
        FittedArm5(Arm5().chain(), base_pose=np.eye(3))


@pytest.mark.parametrize("eps", [1e-4, 1e-3, 1e-2])
def test_perturbed_head_fixates_on_the_chain_and_in_pinocchio(eps):
    for seed in (1, 2):
        for scale in (1.0, 1000.0):
            xml = _urdf(_perturb(_head_joints(scale), eps, scale, seed), "camera")
            fit = FittedPanTilt.from_urdf_string(xml)
            pin = _Pin(xml, "camera")
            assert 0.1 * eps < fit.report.max_angle < 10 * eps
            g = np.random.default_rng(seed)
            for _ in range(15):
                qs = np.array([g.uniform(-3, 3), g.uniform(-1.4, 1.4)])
                T = fit.fk(qs)
                pt = T[:3, 3] + g.uniform(0.5, 3) * scale * T[:3, 2]
                r, ref = fit.ik(pt), fit.nominal.ik(pt)
                assert r.nominal_count == len(ref)
                if eps <= 1e-3:
                    assert not r.lost_labels
                assert any(_wrapped_close(q, qs, 1e-8) for q in r.solutions)
                for q in r.solutions:
                    for F in (fit.chain.fk(q), pin.fk(q)):
                        d = pt - F[:3, 3]
                        z = F[:3, 2]
                        assert z @ d > 0
                        assert np.linalg.norm(d - z * (z @ d)) <= 1e-10 * scale
                        assert np.arctan2(np.linalg.norm(np.cross(z, d)), z @ d) <= 1e-10


def test_nominal_head_fits_exactly_and_gives_pan_tilt_branches(rng):
    head = PanTilt()
    fit = FittedPanTilt(head.chain())
    assert fit.report.max_angle < 1e-15 and fit.report.names == ["pan", "tilt", "camera"]
    for _ in range(30):
        pt = rng.uniform(-3, 3, 3)
        np.testing.assert_allclose(fit.ik(pt).solutions, head.ik(pt).solutions, rtol=0, atol=1e-12)


def test_other_families_and_bad_input_are_refused():
    j = _arm_joints()
    j[1][4] = [1, 0, 0]  # shoulder about x
    with pytest.raises(ValueError, match=r"shoulder.*1\.5708 rad.*max_angle = 0\.05.*not of the Arm5 family"):
        FittedArm5.from_urdf_string(_urdf(j, "gripper"))
    j6 = _arm_joints()
    j6.insert(5, ["extra", "revolute", [0, 0.01, 0], [0, 0, 0], [0, 1, 0], -1, 1])
    with pytest.raises(ValueError, match="expected a chain of 5 revolute joints, got 6"):
        FittedArm5.from_urdf_string(_urdf(j6, "gripper"))
    with pytest.raises(ValueError, match="expected a chain of 2 revolute joints, got 5"):
        FittedPanTilt(Arm5().chain())
    with pytest.raises(ValueError, match="expected a chain of 5 revolute joints, got 2"):
        FittedArm5(PanTilt().chain())
    with pytest.raises(ValueError, match=r"max_angle = 0\.001"):
        FittedArm5.from_urdf_string(_urdf(_perturb(_arm_joints(), 1e-2, 1, 1), "gripper"), max_angle=1e-3)
    fit = FittedArm5(Arm5().chain())
    with pytest.raises(ValueError, match="not orthonormal"):
        fit.ik(2 * np.eye(4))
    with pytest.raises(ValueError, match="NaN"):
        fit.ik(np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match=r"expected a pose \(4,4\), or a position \(3,\)"):
        fit.ik(np.zeros(2), np.ones(3))
    with pytest.raises(ValueError, match=r"direction: expected shape \(3,\)"):
        fit.ik(np.zeros(3), np.ones(4))
    with pytest.raises(ValueError, match=r"plane: expected a normal \(3,\) or \[n, d\] \(4,\)"):
        fit.ik(np.ones(3), plane=np.ones(2))
    with pytest.raises(ValueError):
        fit.ik(np.ones(3), plane=np.zeros(3))
    with pytest.raises(ValueError, match="carries its own plane"):
        fit.ik(np.eye(4), plane=np.ones(3))
    with pytest.raises(ValueError, match="non-zero"):
        fit.ik(np.ones(3), np.zeros(3))
    with pytest.raises(ValueError, match=r"\(N,4,4\)"):
        fit.ik_batch(np.eye(4))
    with pytest.raises(ValueError, match=r"q: expected shape \(5,\)"):
        fit.fk(np.zeros(4))


def test_pickle_and_batch_agree_with_single_calls():
    xml = _urdf(_perturb(_arm_joints(), 1e-3, 1, 3), "gripper")
    fit = FittedArm5.from_urdf_string(xml)
    copy = pickle.loads(pickle.dumps(fit))
    np.testing.assert_array_equal(copy.report.angle, fit.report.angle)
    g = np.random.default_rng(3)
    Q = g.uniform(*fit.nominal.limits, size=(20, 5))
    T = fit.fk(Q)
    b = fit.ik_batch(T)
    assert b["q"].shape == (20, 8, 5) and b["status"].shape == (20, 8)
    for i in range(20):
        r = copy.ik(T[i])
        assert len(r) == int(np.sum(b["status"][i] == 0))
        for lab, q in zip(r.labels, r.solutions):
            np.testing.assert_array_equal(b["q"][i, b["labels"].index(lab)], q)
    head = FittedPanTilt(PanTilt().chain())
    assert pickle.loads(pickle.dumps(head)).report.names == ["pan", "tilt", "camera"]
    assert isinstance(fit.chain, cgakin.Chain)


def test_plane_and_position_batches_equal_single_calls_and_check_shapes():
    """ik_batch of (N,3) positions, with and without planes: entry for entry the single calls'
    answers, bit for bit (the same polish, in the same order), for a 1e-2 arm; bad shapes
    raise ValueError naming the shape."""
    from cgakin.ik import _label_bits

    fit = FittedArm5.from_urdf_string(_urdf(_perturb(_arm_joints(), 1e-2, 1, 6), "gripper"))
    Q = np.random.default_rng(6).uniform(*fit.nominal.limits, size=(40, 5))
    T = fit.fk(Q)
    P, Nrm = T[:, :3, 3], T[:, :3, 0]
    b = fit.ik_batch(P, plane=Nrm)
    assert b["q"].shape == (40, 32, 5) and b["status"].shape == (40, 32) and b["count"].shape == (40,)
    b4 = fit.ik_batch(P, plane=np.hstack([Nrm, np.ones((40, 1))]))  # [n, d]: only n is used
    for key in ("q", "status", "branch", "count"):
        np.testing.assert_array_equal(b4[key], b[key])
    found = 0
    for i in range(40):
        _, _, q, labels, ok, status, pr, orr, _ = fit._core.ik_plane(P[i], Nrm[i])
        k = int(b["count"][i])
        assert k == len(labels) and np.all(b["status"][i, k:] == -1) and np.isnan(b["q"][i, k:]).all()
        np.testing.assert_array_equal(b["q"][i, :k], q)
        np.testing.assert_array_equal(b["position_residual"][i, :k], pr)
        np.testing.assert_array_equal(b["orientation_residual"][i, :k], orr)
        np.testing.assert_array_equal(b["within_limits"][i, :k], ok)
        assert list(status) == [["converged", "lost", "duplicate", "other_plane"][c] for c in b["status"][i, :k]]
        for lab, bits in zip(labels, b["branch"][i, :k]):  # label bits, the root number in bits 4..
            assert bits == _label_bits(lab) | (int(lab.split("#")[1]) << 4)
        found += any(_wrapped_close(qq, Q[i], 1e-8) for qq in b["q"][i][b["status"][i] == 0])
        r = fit.ik(P[i], plane=Nrm[i])
        np.testing.assert_array_equal(r.solutions, b["q"][i][b["status"][i] == 0])
    assert found == 40  # q* on every target (the extra seeds, as the single call)
    bp = fit.ik_batch(P)
    assert bp["q"].shape == (40, 8, 5) and len(bp["labels"]) == 8
    for i in range(40):
        r = fit.ik(P[i])
        assert len(r) == int(np.sum(bp["status"][i] == 0))
        for lab, q in zip(r.labels, r.solutions):
            np.testing.assert_array_equal(bp["q"][i, bp["labels"].index(lab)], q)
            assert np.linalg.norm(fit.chain.fk(q)[:3, 3] - P[i]) <= 1e-10
    assert fit.ik_batch(np.zeros((0, 3)), plane=np.zeros((0, 3)))["q"].shape == (0, 32, 5)
    with pytest.raises(ValueError, match=r"got shape \(40, 2\)"):
        fit.ik_batch(P[:, :2])
    with pytest.raises(ValueError, match=r"got shape \(3,\)"):
        fit.ik_batch(P[0], plane=Nrm[0])
    with pytest.raises(ValueError, match=r"planes: expected shape \(N,3\) normals or \(N,4\) .* N = 40 .* got \(40,2\)"):
        fit.ik_batch(P, plane=Nrm[:, :2])
    with pytest.raises(ValueError, match=r"N = 40 .* got \(5,3\)"):
        fit.ik_batch(P, plane=Nrm[:5])
    with pytest.raises(ValueError, match=r"target positions: expected shape \(N,3\), got \(2,4\)"):
        fit._core.ik_position_batch(np.ones((2, 4)))
    bad = Nrm.copy()
    bad[7] = 0.0
    with pytest.raises(ValueError, match=r"target 7: plane normal"):
        fit.ik_batch(P, plane=bad)


def test_one_fitted_arm_shared_by_eight_threads_answers_as_serial():
    """The fitted model is immutable: the GIL-released batch and single calls from 8 threads
    at once give the serial answers bit for bit."""
    from concurrent.futures import ThreadPoolExecutor

    fit = FittedArm5.from_urdf_string(_urdf(_perturb(_arm_joints(), 1e-3, 1, 4), "gripper"))
    T = fit.fk(np.random.default_rng(4).uniform(*fit.nominal.limits, size=(200, 5)))
    serial = fit.ik_batch(T)
    single = [fit.ik(t).solutions for t in T[:20]]
    plane = fit.ik_batch(T[:40, :3, 3], plane=T[:40, :3, 0])  # the GIL-released plane batch too
    with ThreadPoolExecutor(8) as pool:
        batches = list(pool.map(lambda _: fit.ik_batch(T), range(8)))
        singles = list(pool.map(lambda _: [fit.ik(t).solutions for t in T[:20]], range(8)))
        planes = list(pool.map(lambda _: fit.ik_batch(T[:40, :3, 3], plane=T[:40, :3, 0]), range(8)))
    for b in batches:
        np.testing.assert_array_equal(b["q"], serial["q"])
        np.testing.assert_array_equal(b["status"], serial["status"])
    for b in planes:
        np.testing.assert_array_equal(b["q"], plane["q"])
        np.testing.assert_array_equal(b["branch"], plane["branch"])
    for s in singles:
        for a, b in zip(s, single):
            np.testing.assert_array_equal(a, b)


def test_compiled_cores_pickle_through_chain_and_bounds():
    xml = _urdf(_perturb(_head_joints(), 1e-3, 1, 5), "camera")
    for core in (FittedArm5.from_urdf_string(_urdf(_perturb(_arm_joints(), 1e-3, 1, 5), "gripper"))._core,
                 FittedPanTilt.from_urdf_string(xml, max_angle=0.02)._core):
        copy = pickle.loads(pickle.dumps(core))
        assert copy.max_angle == core.max_angle and copy.max_offset_rel == core.max_offset_rel
        np.testing.assert_array_equal(copy.report["offset"], core.report["offset"])
        np.testing.assert_array_equal(copy.chain.fk(np.zeros(copy.chain.dof)), core.chain.fk(np.zeros(core.chain.dof)))


def test_extra_seeds_off_polishes_the_nominal_branches_only():
    """extra_seeds=False: exactly one entry per branch of the nominal arm at the target (the
    polish of that seed, the same q as with the extra seeds on); the extra seeds only add
    solutions, each on the chain (FK truth).  The batch agrees with the single calls."""
    fit = FittedArm5.from_urdf_string(_urdf(_perturb(_arm_joints(), 1e-2, 1, 3), "gripper"))
    nom, chain = fit.nominal, fit.chain
    Q = np.random.default_rng(3).uniform(*nom.limits, size=(25, 5))
    added = 0
    for qs in Q:
        T = chain.fk(qs)
        p, n = T[:3, 3], T[:3, 0]
        off, on = fit.ik(p, plane=n, extra_seeds=False), fit.ik(p, plane=n)
        assert off.nominal_count == len(nom.ik(p, plane=n).labels)
        assert set(map(tuple, np.round(off.solutions, 12))) <= set(map(tuple, np.round(on.solutions, 12)))
        added += len(on) - len(off)
        for q in on.solutions:
            F = chain.fk(q)
            assert np.linalg.norm(F[:3, 3] - p) <= 1e-10 and abs(F[:3, 2] @ n) <= 1e-10
    assert added > 0  # at 1e-2 some roots of the chain have no nominal branch nearby
    T5 = chain.fk(Q[:5])
    b = fit.ik_batch(T5[:, :3, 3], plane=T5[:, :3, 0], extra_seeds=False)
    for i in range(5):
        assert int(b["count"][i]) == fit.ik(T5[i, :3, 3], plane=T5[i, :3, 0], extra_seeds=False).nominal_count


def test_extra_seeds_must_be_a_bool():
    fit = FittedArm5.from_urdf_string(_urdf(_perturb(_arm_joints(), 1e-3, 1, 3), "gripper"))
    for bad in ("no", 0, None):
        with pytest.raises(ValueError, match="extra_seeds: expected True or False"):
            fit.ik([0.3, 0.2, 0.1], plane=[1.0, 0, 0], extra_seeds=bad)
        with pytest.raises(ValueError, match="extra_seeds"):
            fit.ik_batch(np.zeros((2, 3)), plane=np.tile([1.0, 0, 0], (2, 1)), extra_seeds=bad)
