"""Bad input of the entry points added after test_bad_input.py reached its size limit:
acquisition and search (cgakin.control.SpiralSearch, Acquisition, and the acquisition
arguments of FixationLoop and cgakin.sim.ClosedLoop) and the 6R arms (cgakin.ik.UrArm, OpwArm).
Each probe must raise ValueError naming the value.  Counted by test_bad_input_coverage.py."""
from __future__ import annotations

import numpy as np
import pytest

import cgakin as cg
import cgakin.sim  # noqa: F401  (cg.sim)

nan = np.nan
HEAD = cg.control.StereoHead()
SEARCH = cg.control.SpiralSearch(HEAD)
RIG = HEAD.rig(np.zeros(2))
PTC = cg.control.PanTiltController(HEAD)


UR = cg.ik.UrArm()
UR_T = UR.fk(np.zeros(6))
OPW = cg.ik.OpwArm()
OPW_T = OPW.fk(np.zeros(6))


def _acq(**kw):
    return cg.control.Acquisition(HEAD, **kw)


BAD = {
    "SpiralSearch speed 0": lambda: cg.control.SpiralSearch(HEAD, speed=0.0),
    "SpiralSearch speed nan": lambda: cg.control.SpiralSearch(HEAD, speed=nan),
    "SpiralSearch pitch -1": lambda: cg.control.SpiralSearch(HEAD, pitch=-1.0),
    "SpiralSearch gain inf": lambda: cg.control.SpiralSearch(HEAD, gain=np.inf),
    "SpiralSearch max_rate 0": lambda: cg.control.SpiralSearch(HEAD, max_rate=0.0),
    "SpiralSearch max_rate (3,)": lambda: cg.control.SpiralSearch(HEAD, max_rate=(1.0, 1.0, 1.0)),
    "SpiralSearch head a PanTilt": lambda: cg.control.SpiralSearch(cg.ik.PanTilt()),
    "SpiralSearch.reference t -1": lambda: SEARCH.reference((0.0, 0.0), -1.0),
    "SpiralSearch.reference t nan": lambda: SEARCH.reference((0.0, 0.0), nan),
    "SpiralSearch.reference centre nan": lambda: SEARCH.reference((nan, 0.0), 1.0),
    "SpiralSearch.reference centre (3,)": lambda: SEARCH.reference((0.0, 0.0, 0.0), 1.0),
    "SpiralSearch.coverage_time centre inf": lambda: SEARCH.coverage_time((np.inf, 0.0)),
    "SpiralSearch.rates dt 0": lambda: SEARCH.rates((0.0, 0.0), 1.0, (0.0, 0.0), 0.0),
    "SpiralSearch.rates q nan": lambda: SEARCH.rates((0.0, 0.0), 1.0, (nan, 0.0), 0.04),
    "Acquisition coast -1": lambda: _acq(coast=-1),
    "Acquisition coast 1.5": lambda: _acq(coast=1.5),
    "Acquisition handover_time -1": lambda: _acq(handover_time=-1.0),
    "Acquisition handover_time nan": lambda: _acq(handover_time=nan),
    "Acquisition prior_distance 0": lambda: _acq(prior_distance=0.0),
    "Acquisition pattern a dict": lambda: _acq(pattern={"speed": 1.0}),
    "Acquisition head None": lambda: cg.control.Acquisition(None),
    "Acquisition.update q nan": lambda: _acq().update(True, False, False, False, (nan, 0.0)),
    "Acquisition.update q (4,)": lambda: _acq().update(True, False, False, False, np.zeros(4)),
    "Acquisition.ray_target camera 2": lambda: _acq().ray_target(RIG, 2, (1.0, 2.0)),
    "Acquisition.ray_target uv nan": lambda: _acq().ray_target(RIG, 0, (nan, 2.0)),
    "Acquisition.ray_target uv (3,)": lambda: _acq().ray_target(RIG, 0, (1.0, 2.0, 3.0)),
    "Acquisition.command rates nan": lambda: _acq().command((nan, 0.0), (0.0, 0.0), 0.04),
    "Acquisition.command rates (4,)": lambda: _acq().command(np.zeros(4), (0.0, 0.0), 0.04),
    "Acquisition.command dt 0": lambda: _acq().command((0.0, 0.0), (0.0, 0.0), 0.0),
    "Acquisition.command q inf": lambda: _acq().command((0.0, 0.0), (np.inf, 0.0), 0.04),
    "Acquisition.search_rates dt -1": lambda: _acq().search_rates((0.0, 0.0), -1.0),
    "FixationLoop background median": lambda: cg.control.FixationLoop(PTC, background="median"),
    "FixationLoop acquisition a SpiralSearch": lambda: cg.control.FixationLoop(PTC, acquisition=SEARCH),
    "FixationLoop controller an IbvsController":
        lambda: cg.control.FixationLoop(cg.control.IbvsController(HEAD)),
    "ClosedLoop acquisition yes": lambda: cg.sim.ClosedLoop(cg.sim.RendererSim(HEAD), PTC, acquisition="yes"),
    "ClosedLoop coast twice": lambda: cg.sim.ClosedLoop(cg.sim.RendererSim(HEAD), PTC, coast=2,
                                                       acquisition=_acq(coast=3)),
    "UrArm a2 0": lambda: cg.ik.UrArm(a2=0.0),
    "UrArm d1 nan": lambda: cg.ik.UrArm(d1=nan),
    "UrArm limits lower > upper": lambda: cg.ik.UrArm(limits=(np.zeros(6), -np.ones(6))),
    "UrArm limits (5,)": lambda: cg.ik.UrArm(limits=(np.zeros(5), np.ones(5))),
    "UrArm.preset ur7": lambda: cg.ik.UrArm.preset("ur7"),
    "UrArm.fk q (5,)": lambda: UR.fk(np.zeros(5)),
    "UrArm.fk q nan": lambda: UR.fk(np.full(6, nan)),
    "UrArm.ik scaled pose": lambda: UR.ik(2.0 * UR_T),
    "UrArm.ik reflected pose": lambda: UR.ik(np.diag([1.0, 1.0, -1.0, 1.0])),
    "UrArm.ik nan pose": lambda: UR.ik(np.full((4, 4), nan)),
    "UrArm.ik (3,4)": lambda: UR.ik(UR_T[:3]),
    "UrArm.ik_batch (4,4)": lambda: UR.ik_batch(UR_T),
    "UrArm.ik_batch sheared": lambda: UR.ik_batch(np.array([UR_T, UR_T + np.eye(4) * [0.1, 0, 0, 0]])),
    "OpwArm c2 0": lambda: cg.ik.OpwArm(c2=0.0),
    "OpwArm b inf": lambda: cg.ik.OpwArm(b=np.inf),
    "OpwArm limits nan": lambda: cg.ik.OpwArm(limits=(np.full(6, nan), np.ones(6))),
    "OpwArm.preset abb_irb9999": lambda: cg.ik.OpwArm.preset("abb_irb9999"),
    "OpwArm.fk q (7,)": lambda: OPW.fk(np.zeros(7)),
    "OpwArm.ik scaled pose": lambda: OPW.ik(2.0 * OPW_T),
    "OpwArm.ik nan pose": lambda: OPW.ik(np.full((4, 4), nan)),
    "OpwArm.ik (4,3)": lambda: OPW.ik(OPW_T[:, :3]),
    "OpwArm.ik_batch (4,4)": lambda: OPW.ik_batch(OPW_T),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_raises_value_error(name):
    with pytest.raises(ValueError):
        BAD[name]()
