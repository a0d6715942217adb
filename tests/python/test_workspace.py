"""Capability maps (cgakin.workspace) against independent truths.

* Monte-Carlo forward kinematics: joint vectors drawn uniformly within the limits, the
  tool points binned into the map's voxels (the stated density: 200 000 samples, about
  30 per reached voxel of 4 cm).  A voxel's index is computed at its centre, so the
  comparison leaves out one layer of voxels at the boundary (where the centre may lie
  just outside the reachable set although a sample in the voxel lies inside):
    - every voxel that FK samples reach, with all 6 face neighbours reached too, has a
      non-zero index;
    - every voxel the map calls unreachable, with all 26 neighbours unreachable too, has
      no FK sample within half a voxel (in fact within one voxel) of its centre.
  Negative controls show the checks fail for the map of a different arm.
* Section 8.1 in closed form: the outer sphere S_e (distance d1 + d2 + d3 from the
  shoulder circle in the meridian plane); voxel centres on it (a Pythagorean grid) are
  tangent, those outside unreachable, those inside not; in metres and millimetres.
* A numerical chain (base yaw + two links) against its shell |l1 - l2| <= r <= l1 + l2.
* Dask: a LocalCluster of 2 worker processes (the robot pickled to them) gives the local
  map bit for bit.
"""
import numpy as np
import pytest
from scipy import ndimage
from scipy.spatial import cKDTree

from cgakin import Arm5, Chain, PanTilt
from cgakin.workspace import capability_map, estimate_bytes, fibonacci_directions, load_map

BOX = [(-0.52, -0.36, -0.52), (0.52, 0.6, 0.52)]
VOXEL = 0.04
SAMPLES = 200_000


@pytest.fixture(scope="module")
def arm_map():
    return capability_map(Arm5(), BOX, VOXEL, 60, progress=False)


def _fk_samples(arm, n, seed=1):
    rng = np.random.default_rng(seed)
    return arm.fk(rng.uniform(*arm.limits, (n, 5)))[:, :3, 3]


def _hits(m, p):
    ijk = m.voxel_of(p)
    ijk = ijk[ijk[:, 0] >= 0]
    hit = np.zeros(m.shape, bool)
    hit[tuple(ijk.T)] = True
    return hit


def _fk_reached_interior_zero(m, p):
    """Voxels reached by FK samples, with all 6 face neighbours reached, but index 0."""
    interior = ndimage.binary_erosion(_hits(m, p), ndimage.generate_binary_structure(3, 1), border_value=0)
    return int(np.count_nonzero(interior & (m.index == 0))), int(np.count_nonzero(interior))


def _unreachable_core_distances(m, p):
    """Distance of the nearest FK sample from the centre of each voxel of index 0 whose 26
    neighbours have index 0 too."""
    core = ndimage.binary_erosion(m.index == 0, np.ones((3, 3, 3), bool), border_value=1)
    d, _ = cKDTree(p).query(m.centres()[core.ravel()])
    return d


def test_arm_map_against_monte_carlo_fk(arm_map):
    m = arm_map
    p = _fk_samples(Arm5(), SAMPLES)
    zero, interior = _fk_reached_interior_zero(m, p)
    hit = _hits(m, p)
    assert interior > 0.6 * hit.sum() > 3000  # the checked set is most of the reached voxels
    assert zero == 0
    d = _unreachable_core_distances(m, p)
    assert len(d) > 0.5 * np.count_nonzero(m.index == 0)
    assert d.min() > VOXEL  # the claim (> half a voxel) with a margin
    # the map and the samples agree on the reached volume to the boundary layer
    assert abs(np.count_nonzero(m.index > 0) - hit.sum()) < 0.25 * hit.sum()


def test_monte_carlo_checks_fail_for_another_arm(arm_map):
    """Negative controls: the same checks see a 2-voxel change of the forearm."""
    p_long = _fk_samples(Arm5(d2=0.15 + 2 * VOXEL), SAMPLES // 2)
    assert _unreachable_core_distances(arm_map, p_long).min() < VOXEL / 2
    short = capability_map(Arm5(d2=0.15 - 2 * VOXEL), BOX, VOXEL, 60, progress=False)
    assert _fk_reached_interior_zero(short, _fk_samples(Arm5(), SAMPLES // 2))[0] > 20


def test_arm_map_holds_the_counts(arm_map):
    m = arm_map
    assert m.method == "closed-form" and m.mode == "tool line" and m.problems_per_voxel == 60
    assert m.shape == (26, 24, 26)
    np.testing.assert_array_equal(m.index, m.reached / 60.0)
    assert sum(m.verdict_counts.values()) == m.index.size
    assert sum(m.ik_counts.values()) == m.index.size * 60
    assert m.ik_counts["pruned"] == 60 * m.verdict_counts["unreachable"]
    # a direction is reached only where the position verdict allows it (joint limits ignored there)
    assert not np.any(m.index[m.verdict == 0] > 0)
    assert np.all(m.index <= 1) and np.any(m.index == 1)


def test_sphere_verdict_means_every_direction_without_limits():
    """Section 8.1, Fig. 15a: S_t inside the shell of S_e -- every tool direction works
    (joint limits wide open); unreachable -- none."""
    wide = (-10 * np.ones(5), 10 * np.ones(5))
    for scale in (1.0, 1000.0):
        arm = Arm5(0.125 * scale, 0.1 * scale, 0.2 * scale, 0.15 * scale, 0.08 * scale, limits=wide)
        m = capability_map(arm, np.array(BOX) * scale, 2 * VOXEL * scale, 40, progress=False)
        assert m.verdict_counts["sphere"] > 50
        assert np.all(m.index[m.verdict == 3] == 1.0)
        assert np.all(m.index[m.verdict == 0] == 0.0)
        circle = m.index[m.verdict == 2]
        assert np.mean((circle > 0) & (circle < 1)) > 0.8


@pytest.mark.parametrize("scale", [1.0, 1000.0], ids=["m", "mm"])
def test_outer_sphere_voxels_are_tangent(scale):
    """Grid of pitch v with centres at integer multiples of v in the plane z = 0; the arm
    has r0 = h = 5v and d1 + d2 + d3 = 50v, so the centres with (|x|/v - 5)^2 + (y/v - 5)^2
    = 50^2 lie on S_e's meridian circle (Pythagorean triples (30,40), (48,14), ...)."""
    v = 0.01 * scale
    arm = Arm5(d0=np.hypot(5 * v, 5 * v), h=5 * v, d1=0.25 * scale, d2=0.17 * scale, d3=0.08 * scale)
    n = 121
    lo = -60.5 * v
    m = capability_map(arm, [(lo, lo, -0.5 * v), (lo + n * v, lo + n * v, 0.5 * v)], v, 8, progress=False)
    assert m.shape == (n, n, 1)
    i = np.arange(n)[:, None] - 60
    j = np.arange(n)[None, :] - 60
    q = (np.abs(i) - 5) ** 2 + (j - 5) ** 2  # squared meridian distance from the nearer shoulder, in v^2
    verdict = m.verdict[:, :, 0]
    on = q == 2500
    assert np.count_nonzero(on) >= 16
    assert np.all(verdict[on] == 1)  # tangent
    assert np.all(verdict[q > 2500] == 0)  # unreachable outside S_e
    assert np.all(np.isin(verdict[(q < 2500) & (q > 0)], [2, 3, 4]))  # circle / sphere / base axis inside
    assert m.verdict_counts["tangent"] == np.count_nonzero(on)
    # on S_e the wrist p2 has one place (Fig. 14b): the tool must point straight away from the shoulder
    assert np.all(m.index[:, :, 0][on] <= 1 / 8)


def test_numerical_chain_against_its_shell():
    """Base yaw + shoulder + elbow, no limits: the tip reaches exactly the shell
    |l1 - l2| <= r <= l1 + l2 around the origin."""
    l1, l2 = 0.4, 0.25
    chain = Chain.from_dh([[0, np.pi / 2, 0, 0], [l1, 0, 0, 0], [l2, 0, 0, 0]])
    v = 0.1
    m = capability_map(chain, [(-0.7, -0.7, -0.7), (0.7, 0.7, 0.7)], v, progress=False)
    assert m.method == "numerical" and m.mode == "position" and m.problems_per_voxel == 1
    r = np.linalg.norm(m.centres(), axis=1).reshape(m.shape)
    inside = (r > l1 - l2 + 0.02) & (r < l1 + l2 - 0.02)
    outside = (r < l1 - l2 - 0.02) | (r > l1 + l2 + 0.02)
    assert inside.sum() > 100 and outside.sum() > 100
    assert np.all(m.index[inside] == 1)
    assert np.all(m.index[outside] == 0)
    assert m.verdict_counts["converged"] == np.count_nonzero(m.index)


def test_six_dof_chain_poses_with_rolls():
    """A UR5 (DH): pose mode, directions x rolls; beyond the reach (1 m) nothing, and at a
    comfortable point in front of the base every tool direction with every roll."""
    ur5 = [[0, np.pi / 2, 0.089159, 0], [-0.425, 0, 0, 0], [-0.39225, 0, 0, 0],
           [0, np.pi / 2, 0.10915, 0], [0, -np.pi / 2, 0.09465, 0], [0, 0, 0.0823, 0]]
    chain = Chain.from_dh(ur5)
    m = capability_map(chain, [(0.3, 0.1, 0.2), (1.5, 0.3, 0.4)], 0.2, 6, rolls=2, progress=False,
                       ik_options=dict(max_attempts=12))
    assert m.mode == "pose" and m.problems_per_voxel == 12 and m.shape == (6, 1, 1)
    x = m.axes[0]
    assert np.all(m.index[x > 1.1] == 0)
    assert m.index[0, 0, 0] == 1.0  # (0.4, 0.2, 0.3)


def test_pan_tilt_map():
    head = PanTilt()
    m = capability_map(head, [(-0.4, 0.1, -0.4), (0.4, 0.5, 0.4)], 0.05, progress=False)
    d = np.linalg.norm(m.centres() - [0, head.h, 0], axis=1).reshape(m.shape)
    # fixation needs the target farther than d2 from the tilt centre p1 (eqs 114-118)
    assert np.all(m.verdict[d < head.d2 * 0.99] == 0)
    assert m.verdict_counts["unreachable"] == np.count_nonzero(d < head.d2)
    # outside S_1 the tilt limits [-pi/2, pi/2] leave out only targets almost straight above or below p1
    far = d > head.d2 * 1.01
    missed = far & (m.index == 0)
    rho = np.hypot(m.centres()[:, 0], m.centres()[:, 2]).reshape(m.shape)
    assert np.all(rho[missed] < head.d2 + m.voxel)
    assert np.count_nonzero(m.index[far] == 1) > 0.95 * np.count_nonzero(far)


def test_the_kernel_answers_as_ik_batch():
    """The compiled block kernel gives, voxel by voxel, the counts of the public Arm5.ik_batch
    on the poses (tool z = the direction, match_plane=False)."""
    from cgakin import workspace as ws

    arm = Arm5()
    m = capability_map(arm, BOX, 0.13, 30, progress=False, prune=False)
    spec = dict(frames=ws._frames(m.directions, 1), prune=False)
    ref = ws._block_arm5_by_ik_batch(arm, m.centres(), spec)
    np.testing.assert_array_equal(ref[0].reshape(m.shape), m.reached)
    np.testing.assert_array_equal(ref[1].reshape(m.shape), m.verdict)
    assert {k: int(ref[2][i]) for i, k in enumerate(m.verdict_names)} == {k: m.ik_counts[k] for k in m.verdict_names}
    assert m.ik_counts["pruned"] == 0 and np.count_nonzero(m.reached) > 50


def test_local_map_does_not_depend_on_blocks_or_threads(arm_map):
    other = capability_map(Arm5(), BOX, VOXEL, 60, progress=False, block_voxels=333, workers=3)
    np.testing.assert_array_equal(other.index, arm_map.index)
    np.testing.assert_array_equal(other.verdict, arm_map.verdict)
    assert other.ik_counts == arm_map.ik_counts


def test_dask_local_cluster_gives_the_local_map_bit_for_bit(arm_map):
    from distributed import Client, LocalCluster  # dask[distributed] is required here: missing, the test fails

    chain = Chain.from_dh([[0, np.pi / 2, 0, 0], [0.4, 0, 0, 0], [0.25, 0, 0, 0]])
    local_chain = capability_map(chain, [(-0.7, -0.7, -0.7), (0.7, 0.7, 0.7)], 0.2, progress=False)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        remote = capability_map(Arm5(), BOX, VOXEL, 60, client=client, progress=False, block_voxels=1000)
        remote_chain = capability_map(chain, [(-0.7, -0.7, -0.7), (0.7, 0.7, 0.7)], 0.2, client=client,
                                      progress=False, block_voxels=50)
        assert len(client.scheduler_info()["workers"]) == 2
    assert remote.index.tobytes() == arm_map.index.tobytes()
    assert remote.verdict.tobytes() == arm_map.verdict.tobytes()
    assert remote.ik_counts == arm_map.ik_counts and remote.verdict_counts == arm_map.verdict_counts
    assert remote_chain.index.tobytes() == local_chain.index.tobytes()


def test_save_and_load(tmp_path, arm_map):
    path = arm_map.save(str(tmp_path / "arm.npz"))
    back = load_map(path)
    np.testing.assert_array_equal(back.index, arm_map.index)
    np.testing.assert_array_equal(back.verdict, arm_map.verdict)
    np.testing.assert_array_equal(back.directions, arm_map.directions)
    assert back.shape == arm_map.shape and back.voxel == arm_map.voxel
    assert back.robot == dict(type="Arm5", d0=0.125, h=0.1, d1=0.2, d2=0.15, d3=0.08,
                              lower=Arm5().limits[0].tolist(), upper=Arm5().limits[1].tolist())
    import cgakin

    assert back.version == cgakin.__version__
    assert back.ik_counts == arm_map.ik_counts
    chain_path = capability_map(Arm5().chain(), BOX, 0.2, progress=False).save(str(tmp_path / "chain.npz"))
    meta = load_map(chain_path).robot
    assert meta["type"] == "Chain" and meta["joint_names"] == ["base", "shoulder", "elbow", "roll", "wrist"]
    assert len(meta["home_lines"]) == 5 and len(meta["home_lines"][0]) == 32


def test_save_and_load_zarr(tmp_path, arm_map):
    """zarr when it is installed (the venv has it); without it a clear ValueError."""
    try:
        import zarr  # noqa: F401
    except ImportError:
        with pytest.raises(ValueError, match="pip install zarr"):
            arm_map.save(str(tmp_path / "arm.zarr"))
        return
    back = load_map(arm_map.save(str(tmp_path / "arm.zarr")))
    np.testing.assert_array_equal(back.index, arm_map.index)
    np.testing.assert_array_equal(back.verdict, arm_map.verdict)
    assert back.robot == arm_map.robot and back.version == arm_map.version


def test_progress_bar_can_be_turned_off(capsys):
    capability_map(Arm5(), BOX, 0.1, 10, progress=True)
    assert "capability map" in capsys.readouterr().err
    capability_map(Arm5(), BOX, 0.1, 10, progress=False)
    assert capsys.readouterr().err == ""


def test_fibonacci_directions_cover_the_sphere_evenly():
    for n in (10, 100, 1000):
        d = fibonacci_directions(n)
        np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0, atol=1e-15)
        # equal areas: random unit vectors fall into the nearest-direction cells in equal shares
        rng = np.random.default_rng(3)
        u = rng.normal(size=(200 * n, 3))
        u /= np.linalg.norm(u, axis=1)[:, None]
        share = np.bincount(cKDTree(d).query(u)[1], minlength=n) / (200.0)
        assert share.min() > 0.55 and share.max() < 1.45
        assert np.linalg.norm(d.mean(axis=0)) < 1.5 / n


def test_bad_input_is_a_clear_value_error():
    arm = Arm5()
    for v in (0, -0.1, float("nan"), float("inf"), "a"):
        with pytest.raises(ValueError, match="voxel"):
            capability_map(arm, BOX, v, progress=False)
    with pytest.raises(ValueError, match="empty along y"):
        capability_map(arm, [(0, 0.2, 0), (1, 0.2, 1)], 0.1, progress=False)
    with pytest.raises(ValueError, match="empty along x"):
        capability_map(arm, [(1, 0, 0), (0, 1, 1)], 0.1, progress=False)
    with pytest.raises(ValueError, match="bounds"):
        capability_map(arm, [(0, 0), (1, 1)], 0.1, progress=False)
    with pytest.raises(ValueError, match="finite"):
        capability_map(arm, [(0, 0, 0), (np.nan, 1, 1)], 0.1, progress=False)
    # 10^18 voxels: refused before anything is allocated, the size named
    with pytest.raises(ValueError, match=r"too large: .*1e\+18 voxels need about 11\.3 EiB"):
        capability_map(arm, [(0, 0, 0), (1, 1, 1)], 1e-6, progress=False)
    with pytest.raises(ValueError, match=r"8,000 voxels need about .* more than max_bytes = 1\.0 KiB"):
        capability_map(arm, [(0, 0, 0), (1, 1, 1)], 0.05, progress=False, max_bytes=1024)
    assert estimate_bytes(8000, 1) > 8000 * 13
    with pytest.raises(ValueError, match="robot"):
        capability_map("arm", BOX, 0.1, progress=False)
    with pytest.raises(ValueError, match="directions"):
        capability_map(arm, BOX, 0.1, np.zeros((3, 2)), progress=False)
    with pytest.raises(ValueError, match="zero vector"):
        capability_map(arm, BOX, 0.1, np.zeros((3, 3)), progress=False)
    with pytest.raises(ValueError, match="directions"):
        capability_map(arm, BOX, 0.1, 0, progress=False)
    with pytest.raises(ValueError, match="rolls"):
        capability_map(arm, BOX, 0.1, 4, rolls=0, progress=False)
    with pytest.raises(ValueError, match="rolls = 3: .* pose targets"):
        capability_map(arm, BOX, 0.1, 4, rolls=3, progress=False)


def test_capability_experiment_writes_its_figures(tmp_path):
    import json

    from cgakin.experiments.__main__ import main

    assert main(["capability", "--out", str(tmp_path), "--voxel", "0.05", "--directions", "20", "--samples", "50000",
                 "--no-progress"]) == 0
    for name in ("slice.png", "shell.png", "fk_compare.png", "map.npz", "results.json"):
        assert (tmp_path / name).stat().st_size > 1000
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["monte_carlo"]["fk_reached_interior_with_zero_index"] == 0
    assert res["monte_carlo"]["nearest_fk_sample_to_unreachable_core_in_voxels"] > 0.5
    m = load_map(str(tmp_path / "map.npz"))
    assert m.axes[2][m.shape[2] // 2] == pytest.approx(0.0, abs=1e-12)  # the slice is the arm plane
    assert sum(res["verdict_counts"].values()) == res["voxels"] == m.index.size
