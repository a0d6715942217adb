"""The `cgakin` command-line tool (cpp/apps/cli) on OpenCV's real sample pairs.

Every subcommand's --json is parsed and checked against the library's own Python
results (the same algorithms through cgakin._core) and against independent truths: the
board's 25 mm squares, OpenCV's published figures on these pairs (docs/design.md section
5), forward kinematics of every IK branch, the closed-form FK of a planar two-link arm.
Every bad-input case gets exit code 2 and a message naming the file and the problem.
The binary: $CGAKIN_CLI, else build/dev/cgakin, else `cgakin` on PATH; the test fails if
none exists.
"""
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from cgakin import manipulation as mp
from cgakin import vision as cv
from cgakin.ik import Arm5
from cgakin.kinematics import Chain

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "data" / "opencv-samples"
CALIB = ROOT / "data" / "stereo_opencv_samples.yml"


def cli_path():
    for c in (os.environ.get("CGAKIN_CLI"), str(ROOT / "build" / "dev" / "cgakin"), shutil.which("cgakin")):
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return c
    pytest.fail("the cgakin executable is missing: build it (make build) or set CGAKIN_CLI")


def run(*args, code=0):
    p = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True, timeout=300)
    assert p.returncode == code, f"exit {p.returncode} != {code}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


def run_json(*args, code=0):
    return json.loads(run(*args, "--json", code=code).stdout)


@pytest.fixture(scope="module", autouse=True)
def samples():
    if not (SAMPLES / "left01.jpg").exists():
        if os.environ.get("CGAKIN_ALLOW_MISSING_DATA") == "1":
            pytest.skip(f"OpenCV sample data missing in {SAMPLES}")
        pytest.fail(f"OpenCV sample data missing in {SAMPLES}: run data/fetch_opencv_samples.sh")


def img(side, i):
    return str(SAMPLES / f"{side}{i}.jpg")


def assert_angles_close(a, b, atol=1e-12):
    """Joint angles equal modulo 2 pi (a roll of +pi and -pi is the same joint state)."""
    d = np.angle(np.exp(1j * (np.asarray(a, float) - np.asarray(b, float))))
    assert np.all(np.abs(d) <= atol), np.max(np.abs(d))


def pgm(path, w, h, value=128):
    """A flat grey image as binary PGM (OpenCV reads it): no chessboard in it."""
    Path(path).write_bytes(f"P5 {w} {h} 255\n".encode() + bytes([value]) * (w * h))
    return str(path)


# ---------------------------------------------------------------- calibrate
@pytest.fixture(scope="module")
def calibrated(tmp_path_factory):
    d = tmp_path_factory.mktemp("calib")
    out = run_json("calibrate", "--board", "9x6", "--square", "0.025", "--left-glob", str(SAMPLES / "left0*.jpg"),
                   "--right-glob", str(SAMPLES / "right0*.jpg"), "-o", d / "stereo.yml", "--annotate", d / "png")
    return d, out


def test_calibrate_matches_the_library_and_opencvs_figures(calibrated):
    d, out = calibrated
    assert out["ok"] and len(out["pairs"]) == 9 and out["rejected"] == []
    ids = ["01", "02", "03", "04", "05", "06", "07", "08", "09"]
    py = cv.StereoRig.calibrate([cv.read_image(img("left", i)) for i in ids],
                                [cv.read_image(img("right", i)) for i in ids], board=(9, 6), square=0.025)
    assert out["rms"] == pytest.approx(py.rms, abs=1e-9)
    assert out["baseline"] == pytest.approx(py.rig.baseline, abs=1e-12)
    np.testing.assert_allclose([[p["rms_left"], p["rms_right"]] for p in out["pairs"]], py.per_view_errors, atol=1e-9)
    assert out["rms"] <= 0.4965 and out["baseline"] == pytest.approx(0.0836, abs=5e-4)  # OpenCV: 0.496 px, 83.6 mm
    # The written file loads back with the same intrinsics and relative pose.
    rig = cv.StereoRig.load(str(d / "stereo.yml"))
    np.testing.assert_allclose(rig.left.K.ravel(), out["K_left"], atol=1e-9)
    assert rig.baseline == pytest.approx(out["baseline"], abs=1e-12)
    # Annotated images: one per image, the size of the input.
    pngs = sorted((d / "png").glob("*.png"))
    assert len(pngs) == 18 and cv.read_image(str(pngs[0])).shape == (480, 640)


def test_committed_calibration_is_current(calibrated):
    d, out = calibrated
    fresh, committed = cv.StereoRig.load(str(d / "stereo.yml")), cv.StereoRig.load(str(CALIB))
    np.testing.assert_allclose(committed.left.K, fresh.left.K, atol=1e-3)
    assert committed.baseline == pytest.approx(fresh.baseline, abs=1e-6)


def test_calibrate_text_and_ros_pair(tmp_path):
    files = [img("left", i) for i in ("01", "02", "03", "04")] + [img("right", i) for i in ("01", "02", "03", "04")]
    p = run("calibrate", *files, "-o", tmp_path / "rig.yml", "--ros")
    assert "RMS L px" in p.stdout and "baseline" in p.stdout and "check passed" in p.stdout
    rig = cv.StereoRig.load_ros(str(tmp_path / "rig_left.yaml"), str(tmp_path / "rig_right.yaml"))
    assert rig.baseline == pytest.approx(0.0836, abs=2e-3)


def test_calibrate_reports_a_rejected_pair(tmp_path):
    blank = pgm(tmp_path / "blank.pgm", 640, 480)
    files = [img("left", i) for i in ("01", "02", "03")] + [blank] + \
            [img("right", i) for i in ("01", "02", "03", "04")]
    out = run_json("calibrate", *files, "-o", tmp_path / "rig.yml")
    assert out["rejected"] == [{"left": blank, "right": img("right", "04")}] and len(out["pairs"]) == 3


def test_calibrate_result_over_its_rms_limit_exits_1(tmp_path):
    files = [img("left", i) for i in ("01", "02", "03")] + [img("right", i) for i in ("01", "02", "03")]
    out = run_json("calibrate", *files, "-o", tmp_path / "rig.yml", "--max-rms", "0.01", code=1)
    assert not out["ok"] and out["rms"] > 0.01


# ---------------------------------------------------------------- triangulate
def board_spacing(X, cols=9, rows=6, square=0.025):
    X = np.asarray(X).reshape(rows, cols, 3)
    d = np.concatenate([np.linalg.norm(np.diff(X, axis=1), axis=2).ravel(),
                        np.linalg.norm(np.diff(X, axis=0), axis=2).ravel()])
    return np.abs(d - square)


@pytest.mark.parametrize("pair", ["11", "14"])
def test_triangulate_matches_the_library_and_the_board(pair, tmp_path):
    out = run_json("triangulate", "--calib", CALIB, img("left", pair), img("right", pair), "--annotate", tmp_path)
    assert out["ok"] and len(out["points"]) == 54
    rig = cv.StereoRig.load(str(CALIB))
    cl = cv.find_chessboard(cv.read_image(img("left", pair)), (9, 6))
    cr = cv.find_chessboard(cv.read_image(img("right", pair)), (9, 6))
    t = rig.triangulate(cl, cr)
    X = np.array([p["xyz"] for p in out["points"]])
    np.testing.assert_allclose(X, t.points, atol=1e-12)
    np.testing.assert_allclose([p["gap"] for p in out["points"]], t.gap, atol=1e-12)
    np.testing.assert_allclose([p["uv_left"] for p in out["points"]], cl, atol=1e-9)
    # The board's true size: 25 mm squares, spacing error recomputed from the points.
    e = board_spacing(X)
    assert out["board"]["spacing_error_mean"] == pytest.approx(e.mean(), abs=1e-12)
    assert out["board"]["spacing_error_max"] == pytest.approx(e.max(), abs=1e-12)
    assert e.mean() < 0.2e-3
    assert len(list(tmp_path.glob("triangulate_*.png"))) == 2


def test_triangulate_points_csv_equals_board_mode(tmp_path):
    board = run_json("triangulate", "--calib", CALIB, img("left", "12"), img("right", "12"))
    rows = [p["uv_left"] + p["uv_right"] for p in board["points"][:5]]
    csv = tmp_path / "uv.csv"
    csv.write_text("u_left,v_left,u_right,v_right\n" + "\n".join(",".join(f"{v:.17g}" for v in r) for r in rows))
    out = run_json("triangulate", "--calib", CALIB, img("left", "12"), img("right", "12"), "--points", csv)
    assert "board" not in out
    np.testing.assert_allclose([p["xyz"] for p in out["points"]], [p["xyz"] for p in board["points"][:5]],
                               atol=1e-12)
    text = run("triangulate", "--calib", CALIB, img("left", "12"), img("right", "12")).stdout
    assert "gap (mm)" in text and "spacing error mean" in text


# ---------------------------------------------------------------- touch
def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return Rz @ Ry @ Rx


MOUNT = [-0.15, 0.35, 0.0, -90.0, 0.0, -110.0]  # camera z forward -> arm x, pitched 20 deg down


def test_touch_matches_the_library_ik_and_fk(tmp_path):
    out = run_json("touch", "--calib", CALIB, img("left", "11"), img("right", "11"), "--mount", *MOUNT,
                   "--annotate", tmp_path)
    assert out["ok"] and out["corner"] == 22
    tri = run_json("triangulate", "--calib", CALIB, img("left", "11"), img("right", "11"))
    pc = np.array(tri["points"][22]["xyz"])
    np.testing.assert_allclose(out["p_camera"], pc, atol=1e-12)
    R = rpy_matrix(*np.radians(MOUNT[3:]))
    pt = R @ pc + MOUNT[:3]  # x_arm = R x_cam + t, as a matrix (the tool uses the motor)
    np.testing.assert_allclose(out["p_arm"], pt, atol=1e-12)
    py = Arm5().ik(pt)
    assert out["reach"] == py.reach and [b["label"] for b in out["branches"]] == list(py.labels)
    assert_angles_close([b["q"] for b in out["branches"]], py.solutions, atol=1e-9)
    arm = Arm5()
    for b in out["branches"]:
        assert np.linalg.norm(arm.fk(np.array(b["q"]))[:3, 3] - pt) < 1e-9
    assert len(list(tmp_path.glob("touch_*.png"))) == 2


def test_touch_mount_file_equals_the_flag_and_head_on(tmp_path):
    R = rpy_matrix(*np.radians(MOUNT[3:]))
    f = tmp_path / "mount.yml"
    f.write_text("%YAML:1.0\n---\nR: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [" +
                 ", ".join(f"{v:.17g}" for v in R.ravel()) + "]\nt: [-0.15, 0.35, 0.0]\n")
    a = run_json("touch", "--calib", CALIB, img("left", "11"), img("right", "11"), "--mount-file", f)
    b = run_json("touch", "--calib", CALIB, img("left", "11"), img("right", "11"), "--mount", *MOUNT)
    np.testing.assert_allclose(a["p_arm"], b["p_arm"], atol=1e-12)
    h = run_json("touch", "--calib", CALIB, img("left", "11"), img("right", "11"), "--head-on", "--corner", "30")
    assert h["ok"] and h["corner"] == 30 and h["tool_angle_max"] <= 1e-9
    lt = np.array(h["tool_direction"])
    arm = Arm5()
    for br in h["branches"]:
        T = arm.fk(np.array(br["q"]))
        assert np.linalg.norm(T[:3, 3] - h["p_arm"]) < 1e-9 and T[:3, 2] @ lt / np.linalg.norm(lt) > 1 - 1e-12


def test_touch_out_of_reach_exits_1():
    out = run_json("touch", "--calib", CALIB, img("left", "11"), img("right", "11"),
                   "--mount", 3, 0, 0, 0, 0, 0, code=1)
    assert out["reach"] == "unreachable" and out["branches"] == [] and not out["ok"]


# ---------------------------------------------------------------- track
def test_track_matches_the_library_tracker(tmp_path):
    out = run_json("track", SAMPLES / "vtest.avi", "--max-frames", 25, "--annotate", tmp_path)
    frames = cv.read_video(str(SAMPLES / "vtest.avi"), grey=False, max_frames=25)
    t = cv.CentroidTracker(10, 20, 2000)
    ref = [t.update(f) for f in frames]
    assert out["count"] == 25 and out["ok"]
    for o, r in zip(out["frames"], ref):
        assert o["found"] == bool(r) and o["pixels"] == r.pixels and o["mass"] == pytest.approx(r.mass, abs=1e-6)
        if r:
            assert o["u"] == pytest.approx(r.u, abs=1e-9) and o["v"] == pytest.approx(r.v, abs=1e-9)
    assert not out["frames"][0]["found"] and out["with_target"] >= 20  # people walk in every frame
    assert len(list(tmp_path.glob("track_*.png"))) == 25
    csv = run("track", SAMPLES / "vtest.avi", "--max-frames", 25).stdout.strip().splitlines()
    assert csv[0] == "frame,found,u,v,pixels,mass" and len(csv) == 26
    last = csv[-1].split(",")
    assert float(last[2]) == pytest.approx(out["frames"][-1]["u"], abs=1e-3)


def test_track_glob_of_images():
    out = run_json("track", str(SAMPLES / "left1*.jpg"), "--n", 2, "--min-mass", 0)
    assert out["count"] == 4 and not out["frames"][0]["found"] and out["frames"][1]["found"]


# ---------------------------------------------------------------- ik, fk
@pytest.mark.parametrize("target", [(0.2, 0.3, 0.1), (0.002, 0.25, -0.003)])
def test_ik_position_matches_the_library(target):
    out = run_json("ik", "--arm5", *target)
    py = Arm5().ik(np.array(target))
    assert out["ok"] and out["reach"] == py.reach and [b["label"] for b in out["branches"]] == list(py.labels)
    assert_angles_close([b["q"] for b in out["branches"]], py.solutions)
    assert max(b["fk_error"] for b in out["branches"]) <= 1e-9


def test_ik_direction_and_plane():
    pt, d = np.array([0.25, 0.2, 0.05]), np.array([1.0, -0.5, 0.2])
    out = run_json("ik", "--arm5", *pt, "--direction", *d)
    assert out["ok"] and out["tool_angle_max"] <= 1e-9
    py = Arm5().ik(pt, direction=d)  # both points of P_n2; the tool takes the near one
    near = [(l, q) for l, q in zip(py.labels, py.solutions) if "far" not in l]
    assert [b["label"] for b in out["branches"]] == [l for l, _ in near]
    assert_angles_close([b["q"] for b in out["branches"]], [q for _, q in near])
    n = np.array([0.0, 0.0, 1.0])
    out = run_json("ik", "--arm5", *pt, "--plane", *n)
    arm = Arm5()
    for b in out["branches"]:
        T = arm.fk(np.array(b["q"]))
        assert np.linalg.norm(T[:3, 3] - pt) < 1e-9 and abs(abs(T[:3, 0] @ n) - 1) < 1e-7  # gripper plane pi_t
    text = run("ik", "--arm5", *pt).stdout
    assert "theta1" in text and "check passed" in text


def test_ik_unreachable_exits_1():
    out = run_json("ik", "--arm5", 2, 2, 2, code=1)
    assert out["reach"] == "unreachable" and out["branches"] == []


def test_fk_two_link_closed_form():
    urdf = ROOT / "tests" / "data" / "two_link.urdf"
    q1, q2 = 0.4, -1.1
    out = run_json("fk", "--urdf", urdf, "--tip", "tool", q1, q2)
    T = np.array(out["pose"]).reshape(4, 4)
    xy = [0.7 * np.cos(q1) + 0.4 * np.cos(q1 + q2), 0.7 * np.sin(q1) + 0.4 * np.sin(q1 + q2)]
    np.testing.assert_allclose(T[:2, 3], xy, atol=1e-12)
    np.testing.assert_allclose(T[:2, 0], [np.cos(q1 + q2), np.sin(q1 + q2)], atol=1e-12)
    np.testing.assert_allclose(T, Chain.from_urdf(str(urdf), "tool").fk(np.array([q1, q2])), atol=1e-12)
    assert out["joints"] == ["shoulder", "elbow"]


def test_grasp_matches_the_library_loop_and_reaches_the_circle():
    c, r = np.array([0.22, -0.03, 0.04]), 0.03
    corners = [c + [r, 0, 0], c + [0, 0, r], c + [-r, 0, 0], c + [0.01, 0.06, 0.0]]  # box: base corners, top
    q0 = [0.3, 0.1, 1.2, -0.4, 0.5]
    out = run_json("grasp", "--corners", *np.ravel(corners), "--q0", *q0, "--rho", 0.03)
    g = mp.grasping_circle(*corners)
    py = mp.GraspController(Arm5()).run(g.z_t, np.array(q0), 0.03)
    assert out["ok"] and out["status"] == py.status == "converged" and len(out["steps"]) == len(py.steps)
    np.testing.assert_allclose(out["q"], py.q, atol=1e-12)
    np.testing.assert_allclose(out["target"]["center"], g.target.center, atol=1e-12)
    T = Arm5().fk(np.array(out["q"]))  # the tool reaches the circle's centre along its axis
    assert np.linalg.norm(T[:3, 3] - g.target.center) <= 1e-6 * 0.43
    assert np.linalg.norm(T[:3, 2] - g.target.normal) <= 1.0001e-6
    # The same circle given directly.
    circ = run_json("grasp", "--circle", *g.target.center, *g.target.normal, g.target.radius, "--q0", *q0,
                    "--rho", 0.03)
    np.testing.assert_allclose(circ["q"], out["q"], atol=1e-9)
    bad("grasp", "--circle", 0, 0, 0, 0, 0, 0, 0.1, match="grasping circle:")


def test_demo_without_arguments():
    p = run()
    assert "checks passed" in p.stdout and "FAILED" not in p.stdout


# ---------------------------------------------------------------- bad input: exit 2, naming the problem
def bad(*args, match):
    p = run(*args, code=2)
    assert match in p.stderr, p.stderr
    return p


def test_missing_files(tmp_path):
    bad("triangulate", "--calib", CALIB, tmp_path / "nope.jpg", img("right", "11"), match=f"{tmp_path}/nope.jpg: no such")
    bad("triangulate", "--calib", tmp_path / "no.yml", img("left", "11"), img("right", "11"),
        match=f"{tmp_path}/no.yml: no such calibration file")
    bad("track", tmp_path / "none.avi", match="none.avi: no such video file")
    bad("fk", "--urdf", tmp_path / "r.urdf", "0", match="r.urdf: no such URDF file")
    bad("calibrate", "--left-glob", str(tmp_path / "l*.jpg"), "--right-glob", str(tmp_path / "r*.jpg"), "-o",
        tmp_path / "o.yml", match="no file matches")


def test_unreadable_image(tmp_path):
    junk = tmp_path / "junk.jpg"
    junk.write_bytes(b"not a jpeg at all")
    bad("triangulate", "--calib", CALIB, img("left", "11"), junk, match=f"{junk}: not a readable image")


def test_left_right_counts_differ(tmp_path):
    bad("calibrate", img("left", "01"), img("left", "02"), img("left", "03"), img("right", "01"), img("right", "02"),
        "-o", tmp_path / "o.yml", match="odd count of 5 files")
    bad("calibrate", "--left-glob", str(SAMPLES / "left0*.jpg"), "--right-glob", str(SAMPLES / "right1*.jpg"), "-o",
        tmp_path / "o.yml", match="left and right image counts differ: 9 left, 4 right")


def test_calibration_without_keys(tmp_path):
    text = CALIB.read_text()
    no_t = tmp_path / "no_t.yml"
    no_t.write_text(text[:text.index("\nT:")] + "\n")
    bad("triangulate", "--calib", no_t, img("left", "11"), img("right", "11"), match=f"'{no_t}': missing key 'T'")
    junk = tmp_path / "junk.yml"
    junk.write_text("garbage")
    bad("touch", "--calib", junk, img("left", "11"), img("right", "11"), match=f"'{junk}'")


def test_board_not_found_in_one_image(tmp_path):
    blank = pgm(tmp_path / "blank.pgm", 640, 480)
    bad("triangulate", "--calib", CALIB, img("left", "11"), blank, match=f"{blank}: no 9x6 chessboard found in the right")
    bad("touch", "--calib", CALIB, blank, img("right", "11"), match=f"{blank}: no 9x6 chessboard found in the left")


def test_image_size_differs_from_the_calibration(tmp_path):
    small = pgm(tmp_path / "small.pgm", 320, 240)
    bad("triangulate", "--calib", CALIB, small, img("right", "11"),
        match=f"{small}: image is 320x240 but the calibration's left camera is 640x480")
    bad("calibrate", img("left", "01"), img("left", "02"), small, img("right", "01"), img("right", "02"),
        img("right", "03"), "-o", tmp_path / "o.yml", match=f"{small}: image is 320x240")


def test_bad_options(tmp_path):
    bad("triangulate", "--calib", CALIB, img("left", "11"), img("right", "11"), "--board", "9by6",
        match="--board: expected inner corners as COLUMNSxROWS")
    bad("ik", "--arm5", "1", "x", "2", match="--arm5: expected a number, got 'x'")
    bad("ik", "--arm5", 0.2, 0.3, 0.1, "--frobnicate", match="unknown option --frobnicate")
    bad("fk", "--urdf", ROOT / "tests" / "data" / "two_link.urdf", "--tip", "tool", "0.1",
        match="has 2 joints, got 1 values")
    bad("nonsense", match="unknown command 'nonsense'")
    arm = tmp_path / "arm.yml"
    arm.write_text("%YAML:1.0\n---\nd0: 0.125\nh: 0.1\nd1: 0.2\nd2: 0.15\n")
    bad("ik", "--arm5", 0.2, 0.3, 0.1, "--arm", arm, match=f"{arm}: missing or non-numeric key 'd3'")
    m = tmp_path / "mount.yml"
    m.write_text("%YAML:1.0\n---\nt: [0, 0, 0]\n")
    bad("touch", "--calib", CALIB, img("left", "11"), img("right", "11"), "--mount-file", m,
        match=f"{m}: missing or malformed key 'R'")
