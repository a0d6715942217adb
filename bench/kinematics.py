"""Benchmark cgakin's kinematics against Pinocchio and pygafro in one run.

    PYTHONPATH=build/dev/python python bench/kinematics.py [--quick]

Peers come from bench/requirements-kinematics.txt; a peer that is not
installed is reported as skipped.  Prints per-call times (us) and the ratio
cgakin / peer (< 1 means cgakin is faster) on UR5 and Panda, then the IK
success rate and median time on 1000 random reachable poses per robot.
"""
import argparse
import platform
import sys
import time
import timeit
from pathlib import Path

import numpy as np

from cgakin.kinematics import Chain

ROBOTS = {"UR5": ("ur_description/urdf/ur5_robot.urdf", "ee_link"),
          "Panda": ("panda_description/urdf/panda.urdf", "panda_hand_tcp")}


def erd_path(rel):
    try:
        import example_robot_data as erd

        cand = Path(erd.getModelPath(Path(rel).name)) / rel
        if cand.exists():
            return cand
    except Exception:
        pass
    for p in sys.path:
        cand = Path(p) / "cmeel.prefix/share/example-robot-data/robots" / rel
        if cand.exists():
            return cand
    return None


def per_call(f, number, repeat=7):
    f()  # warm up (caches, allocator, CPU clock)
    timeit.timeit(f, number=max(1, number // 10))
    return min(timeit.repeat(f, number=number, repeat=repeat)) / number * 1e6


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = ap.parse_args()
    n1 = 20000 if args.quick else 100000
    nb = 100000
    try:
        import pinocchio as pin
    except ImportError:
        pin = None
    try:
        import pygafro
    except ImportError:
        pygafro = None
    print(f"machine: {platform.processor() or platform.machine()}, python {platform.python_version()}")
    rows = []
    for name, (rel, tip) in ROBOTS.items():
        path = erd_path(rel)
        if path is None:
            print(f"{name}: example-robot-data not installed, skipped")
            continue
        chain = Chain.from_urdf(str(path), tip=tip)
        rng = np.random.default_rng(0)
        lo, hi = chain.lower, chain.upper
        q = rng.uniform(lo, hi)
        Q = rng.uniform(lo, hi, (nb, chain.dof))
        T_out, J_out = np.empty((4, 4)), np.empty((6, chain.dof))
        cg = {
            "fk single": per_call(lambda: chain.fk(q), n1),
            "fk single (out=)": per_call(lambda: chain.fk(q, T_out), n1),
            "jacobian single": per_call(lambda: chain.jacobian(q), n1),
            "jacobian single (out=)": per_call(lambda: chain.jacobian(q, J_out), n1),
            "fk batch N=1e5 (per item)": per_call(lambda: chain.fk_batch(Q), 3, 3) / nb,
            "jacobian batch N=1e5 (per item)": per_call(lambda: chain.jacobian_batch(Q), 3, 3) / nb,
        }
        # the same into reused result arrays (no page faults of a fresh result)
        T_all, J_all = np.empty((nb, 4, 4)), np.empty((nb, 6, chain.dof))
        cg["fk batch (out=) (per item)"] = per_call(lambda: chain.fk_batch(Q, out=T_all), 3, 3) / nb
        cg["jacobian batch (out=) (per item)"] = per_call(lambda: chain.jacobian_batch(Q, out=J_all), 3, 3) / nb
        peer = {}
        if pin is not None:
            model = pin.buildModelFromUrdf(str(path))
            data = model.createData()
            fid = model.getFrameId(tip)
            qp = pin.neutral(model)
            idx = [model.joints[model.getJointId(n)].idx_q for n in chain.joint_names]
            qp[idx] = q
            LWA = pin.LOCAL_WORLD_ALIGNED
            peer["pin fk single"] = per_call(lambda: pin.forwardKinematics(model, data, qp), n1)
            peer["pin jacobian single"] = per_call(lambda: pin.computeFrameJacobian(model, data, qp, fid, LWA), n1)
            Qp = np.tile(qp, (2000, 1))
            Qp[:, idx] = Q[:2000]

            def pin_fk_loop():
                for x in Qp:
                    pin.framesForwardKinematics(model, data, x)
                    data.oMf[fid].homogeneous

            def pin_jac_loop():
                for x in Qp:
                    pin.computeFrameJacobian(model, data, x, fid, LWA)

            peer["pin fk batch loop (per item)"] = per_call(pin_fk_loop, 1, 3) / 2000
            peer["pin jacobian batch loop (per item)"] = per_call(pin_jac_loop, 1, 3) / 2000
        else:
            print("Pinocchio (pin) not installed: skipped")
        if pygafro is None:
            print("pygafro not installed: skipped (pip install -r bench/requirements-kinematics.txt)")
        else:
            # pygafro ships its own models of the same robots (same joint count);
            # it is timed on those, with random configurations of its own.
            grobot = {"UR5": pygafro.UR5, "Panda": pygafro.FrankaEmikaRobot}[name]()
            gq = grobot.getRandomConfiguration()
            gQ = [grobot.getRandomConfiguration() for _ in range(2000)]
            peer["pygafro getEEMotor"] = per_call(lambda: grobot.getEEMotor(gq), n1 // 4)
            peer["pygafro getEEGeometricJacobian"] = per_call(lambda: grobot.getEEGeometricJacobian(gq), n1 // 4)

            def gafro_fk_loop():
                for x in gQ:
                    grobot.getEEMotor(x)

            def gafro_jac_loop():
                for x in gQ:
                    grobot.getEEGeometricJacobian(x)

            peer["pygafro fk loop (per item)"] = per_call(gafro_fk_loop, 1, 3) / 2000
            peer["pygafro jacobian loop (per item)"] = per_call(gafro_jac_loop, 1, 3) / 2000
        pairs = [("fk single", "pin fk single"), ("fk single (out=)", "pin fk single"),
                 ("jacobian single", "pin jacobian single"), ("jacobian single (out=)", "pin jacobian single"),
                 ("fk batch N=1e5 (per item)", "pin fk batch loop (per item)"),
                 ("fk batch (out=) (per item)", "pin fk batch loop (per item)"),
                 ("jacobian batch N=1e5 (per item)", "pin jacobian batch loop (per item)"),
                 ("jacobian batch (out=) (per item)", "pin jacobian batch loop (per item)"),
                 ("fk single", "pygafro getEEMotor"), ("jacobian single", "pygafro getEEGeometricJacobian"),
                 ("fk batch N=1e5 (per item)", "pygafro fk loop (per item)"),
                 ("fk batch (out=) (per item)", "pygafro fk loop (per item)"),
                 ("jacobian batch N=1e5 (per item)", "pygafro jacobian loop (per item)"),
                 ("jacobian batch (out=) (per item)", "pygafro jacobian loop (per item)")]
        for a, b in pairs:
            rows.append((name, a, cg[a], b, peer.get(b)))
        # IK: 1000 random reachable poses.
        Qik = rng.uniform(lo, hi, (1000, chain.dof))
        ok, times = 0, []
        for i, qq in enumerate(Qik):
            T = chain.fk(qq)
            t0 = time.perf_counter()
            r = chain.ik(T, seed=i)
            times.append(time.perf_counter() - t0)
            ok += r.converged
        rows.append((name, f"IK success {ok / 10:.1f} % (1000 poses), median", float(np.median(times) * 1e6), "", None))
    print(f"\n{'robot':6} {'cgakin':38} {'us':>8}   {'peer':36} {'us':>8} {'ratio':>7}")
    for name, a, ta, b, tb in rows:
        ratio = f"{ta / tb:7.2f}" if tb else "      -"
        tbs = f"{tb:8.3f}" if tb else "       -"
        print(f"{name:6} {a:38} {ta:8.3f}   {b:36} {tbs} {ratio}")


if __name__ == "__main__":
    main()
