"""Chain, Arm5 and PanTilt pickle and deepcopy (so they can go to multiprocessing,
concurrent.futures and Dask workers), and one shared object answers 8 threads at once.

Truth: the original object.  After pickle, deepcopy and a trip through a process pool,
fk, the Jacobian and the IK on random inputs are equal bit for bit; the threads' answers
are equal bit for bit to the serial ones.
"""
import copy
import pickle
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

from cgakin import Arm5, Chain, PanTilt


def _chains():
    ur5 = [[0, np.pi / 2, 0.089159, 0], [-0.425, 0, 0, 0], [-0.39225, 0, 0, 0],
           [0, np.pi / 2, 0.10915, 0], [0, -np.pi / 2, 0.09465, 0], [0, 0, 0.0823, 0]]
    return [
        Chain.from_dh(ur5, lower=-2 * np.pi * np.ones(6), upper=2 * np.pi * np.ones(6)),
        Chain.from_dh([[0.3, 0.2, 0.1, 0.4], [0.2, -1.0, 0.0, 0.0], [0.0, 0.0, 0.05, 0.0]], convention="modified",
                      joint_types="RPR", lower=[-1, 0, -2], upper=[1, 0.3, 2]),
        Chain.from_lines([np.r_[0.1, 0, 0, 0, 0, 1], np.r_[0, 0.2, 0, 1, 0, 0], np.r_[0, 0, 0, 0, 1, 0]],
                         joint_types="RRP", names=["a", "b", "c"], tip=np.eye(4)),
        Arm5().chain(),
    ]


def _random_q(chain, rng, n):
    lo = np.where(np.isfinite(chain.lower), chain.lower, -np.pi)
    hi = np.where(np.isfinite(chain.upper), chain.upper, np.pi)
    return rng.uniform(lo, hi, (n, chain.dof))


def _chain_answers(chain, Q):
    """fk and Jacobians (batch and single) and numerical IK of a few of the poses."""
    T = chain.fk_batch(Q)
    ik = [chain.ik(T[i], seed=i) for i in range(3)]
    return (T, chain.jacobian_batch(Q), np.array([chain.fk(q) for q in Q[:20]]),
            np.array([chain.jacobian(q) for q in Q[:20]]), np.array([r.q for r in ik]),
            np.array([r.converged for r in ik]))


def _arm_answers(arm, Q):
    T = arm.fk(Q)
    b = arm.ik_batch(T)
    one = arm.ik(T[0])
    return T, b.solutions, b.valid, b.reach_code, one.solutions, arm.chain().jacobian_batch(Q)


def _head_answers(head, targets):
    b = head.ik_batch(targets)
    return head.fk(b.solutions[:, 0]), b.solutions, b.valid, head.ik(targets[0]).solutions


def _same(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)


def _state(chain):
    return (chain.dof, chain.joint_names, chain.joint_types, chain.lower.tolist(), chain.upper.tolist(), chain.base,
            chain.tip, [L.to_array().tolist() for L in chain.home_lines], chain.home_pose.tolist())


def _roundtrip_in_process(obj):
    return pickle.loads(pickle.dumps(obj))


@pytest.mark.parametrize("make", [pickle.loads, copy.deepcopy], ids=["pickle", "deepcopy"])
def test_chains_round_trip(make, rng):
    for chain in _chains():
        other = make(pickle.dumps(chain)) if make is pickle.loads else make(chain)
        assert other is not chain
        assert _state(other) == _state(chain)
        Q = _random_q(chain, rng, 300)
        _same(_chain_answers(other, Q), _chain_answers(chain, Q))


def test_arm_and_head_round_trip(rng):
    arm = Arm5(d0=0.13, h=0.09, d1=0.21, d2=0.16, d3=0.07,
               limits=(np.array([-3, -1.5, -2, -3, -2.0]), np.array([3, 1.5, 2, 3, 2.0])))
    head = PanTilt(h=0.4, d2=0.06, limits=(np.array([-2.0, -1.0]), np.array([2.0, 1.2])))
    lo, hi = arm.limits
    Q = rng.uniform(lo, hi, (500, 5))
    P = rng.uniform(-1, 1, (500, 3))
    for other in (pickle.loads(pickle.dumps(arm)), copy.deepcopy(arm)):
        assert repr(other) == repr(arm)
        np.testing.assert_array_equal(np.array(other.limits), np.array(arm.limits))
        _same(_arm_answers(other, Q), _arm_answers(arm, Q))
    for other in (pickle.loads(pickle.dumps(head)), copy.deepcopy(head)):
        assert repr(other) == repr(head)
        _same(_head_answers(other, P), _head_answers(head, P))


def test_through_a_process_pool(rng):
    """The objects go to another process and come back; the worker's answers, computed
    there, equal the local ones."""
    arm, head = Arm5(d3=0.09), PanTilt(h=0.25)
    chains = _chains()
    Q = rng.uniform(*arm.limits, (200, 5))
    P = rng.uniform(-1, 1, (200, 3))
    with ProcessPoolExecutor(max_workers=2) as ex:
        back = list(ex.map(_roundtrip_in_process, [arm, head] + chains))
        remote_arm = ex.submit(_arm_answers, arm, Q).result()
        remote_head = ex.submit(_head_answers, head, P).result()
        Qc = _random_q(chains[0], rng, 100)
        remote_chain = ex.submit(_chain_answers, chains[0], Qc).result()
    _same(_arm_answers(back[0], Q), _arm_answers(arm, Q))
    _same(_head_answers(back[1], P), _head_answers(head, P))
    for c, b in zip(chains, back[2:]):
        assert _state(b) == _state(c)
    _same(remote_arm, _arm_answers(arm, Q))
    _same(remote_head, _head_answers(head, P))
    _same(remote_chain, _chain_answers(chains[0], Qc))


def test_bad_pickle_state_is_a_value_error():
    chain = _chains()[1]
    with pytest.raises(ValueError, match="lower <= upper"):
        Chain.__new__(Chain).__setstate__(([("j", "revolute", (0, 0, 1, 0, 0, 0), (1, 0, 0, 0, 0, 0, 0, 0), 1.0, -1.0)],
                                           (1, 0, 0, 0, 0, 0, 0, 0), "base", "tip"))
    with pytest.raises(ValueError, match="expected 4 entries"):
        Chain.__new__(Chain).__setstate__((1, 2))
    assert chain.dof == 3


def test_one_shared_object_from_8_threads(rng):
    """Batch calls (GIL released, themselves split on two threads) and single calls on ONE
    Chain and ONE Arm5 from 8 threads at once give exactly the serial answers."""
    chain = _chains()[0]
    arm = Arm5()
    jobs = []
    for k in range(16):
        Qc = _random_q(chain, rng, 3000 if k % 2 else 40)  # large batches use the 2-thread split
        Qa = rng.uniform(*arm.limits, (3000 if k % 2 else 40, 5))
        jobs.append((Qc, Qa))

    def work(job):
        Qc, Qa = job
        single = [chain.fk(q) for q in Qc[:30]] + [chain.jacobian(q) for q in Qc[:30]]
        ik = chain.ik(chain.fk(Qc[0]), seed=7)
        return (chain.fk_batch(Qc), chain.jacobian_batch(Qc), np.array(single[:30]), np.array(single[30:]), ik.q,
                *_arm_answers(arm, Qa), np.array([arm.fk(q) for q in Qa[:30]]))

    serial = [work(j) for j in jobs]
    for _ in range(2):
        with ThreadPoolExecutor(max_workers=8) as ex:
            threaded = list(ex.map(work, jobs))
        for s, t in zip(serial, threaded):
            _same(t, s)
