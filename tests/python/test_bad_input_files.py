"""Bad files at every loader: each must raise ValueError naming the file and what
is wrong; never a crash, an OpenCV assertion, an EOFError, or a silently cast value.

What was tried, per loader (the tables below): a missing file, an empty file, the first half
of a valid file (truncated), binary garbage, a renamed key, a matrix with one row too few, a
matrix whose data has one entry too few, NaN and inf entries, a string entry, a non-integer
or non-positive image size, a zero focal length, a 3-entry distortion vector, a scaled
rotation and a NaN translation (stereo), and for URDF: NaN / inf / 2 / 4 / text origin
entries, a zero or NaN axis, a NaN rpy, NaN and reversed limits, an undeclared or missing
parent link, an unknown joint type, a loop, an unknown tip link.  The valid files are the
fuzzing seed corpus (tests/fuzz/corpus), loaded once each so the probes cannot pass by
rejecting everything.
Fixed by this sweep: image_width / image_height of 640.5 in an OpenCV calibration file were
silently truncated to 640 (load_camera, StereoRig.load); load_map of an empty file raised
EOFError, of a missing one FileNotFoundError, of a foreign one a message about allow_pickle.
"""
from __future__ import annotations

import pathlib

import numpy as np
import pytest

import cgakin as cg
import cgakin.workspace  # noqa: F401

CORPUS = pathlib.Path(__file__).resolve().parents[1] / "fuzz" / "corpus"
F = "5.3589999999999998e+02"  # fx in the OpenCV files
FR = "535.89999999999998"  # fx in the ROS files

#: public names these tests probe (read by test_bad_input's coverage check)
FILE_ENTRY_POINTS = ("load_camera", "save_camera", "read_image", "read_video", "load_map", "StereoRig", "Chain",
                     "FittedArm5", "FittedPanTilt")


def _sub(old, new, count=1):
    def f(t):
        assert old in t, f"mutation {old!r} does not apply"
        return t.replace(old, new, count)
    return f


# the mutation of each format: name -> text -> text
OPENCV_YML = {
    "empty": lambda t: "",
    "truncated": lambda t: t[: len(t) // 2],
    "binary garbage": lambda t: "\x00\x01\x02garbage",
    "NaN fx": _sub(F, ".nan"),
    "inf fx": _sub(F, ".inf"),
    "string fx": _sub(F, '"abc"'),
    "zero focal length": _sub(F, "0.", 2),
    "rows 2 of 3": _sub("rows: 3", "rows: 2"),
    "data one short": _sub(" 0., 0., 1. ]", " 0., 0. ]"),
    "image_width 640.5": _sub("image_width: 640", "image_width: 640.5"),
    "image_width -640": _sub("image_width: 640", "image_width: -640"),
    "image_width 0": _sub("image_width: 640", "image_width: 0"),
    "image_width text": _sub("image_width: 640", "image_width: abc"),
    "distortion 3 of 5": _sub("cols: 5", "cols: 3"),
}
CAMERA_YML = {**OPENCV_YML, "key renamed": _sub("camera_matrix", "camera_matrx")}
STEREO_YML = {**OPENCV_YML, "key renamed": _sub("M1", "X1"),
              "R scaled 2x": _sub("data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]", "data: [ 2., 0., 0., 0., 2., 0., 0., 0., 2. ]"),
              "T NaN": _sub("-1.2000000000000000e-01, 0., 0. ]", ".nan, 0., 0. ]")}
CAMERA_XML = {
    "empty": lambda t: "",
    "truncated": lambda t: t[: len(t) // 2],
    "NaN fx": _sub(F, "nan"),
    "inf fx": _sub(F, "inf"),
    "string fx": _sub(F, "abc"),
    "rows 2 of 3": _sub("<rows>3</rows>", "<rows>2</rows>"),
    "data one short": _sub(" 0. 0. 1.</data>", " 0. 0.</data>"),
    "distortion 3 of 5": _sub("<cols>5</cols>", "<cols>3</cols>"),
    "key renamed": lambda t: t.replace("camera_matrix", "camera_matrx"),
    "image_width 640.5": _sub("<image_width>640", "<image_width>640.5"),
    "image_width -640": _sub("<image_width>640", "<image_width>-640"),
}
ROS_YAML = {
    "empty": lambda t: "",
    "truncated": lambda t: t[: len(t) // 2],
    "binary garbage": lambda t: "\x00\x01\x02garbage",
    "NaN fx": _sub(FR, ".nan"),
    "inf fx": _sub(FR, ".inf"),
    "string fx": _sub(FR, '"abc"'),
    "zero focal length": _sub(FR, "0", 2),
    "rows 2 of 3": _sub("rows: 3", "rows: 2"),
    "data one short": _sub(", 0, 0, 1]", ", 0, 0]"),
    "distortion 3 of 5": _sub("cols: 5", "cols: 3"),
    "key renamed": lambda t: t.replace("camera_matrix", "camera_matrx"),
    "image_width 640.5": _sub("image_width: 640", "image_width: 640.5"),
    "image_width 0": _sub("image_width: 640", "image_width: 0"),
}
URDF = {
    "empty": lambda t: "",
    "truncated": lambda t: t[: len(t) // 2],
    "binary garbage": lambda t: "\x00\x01garbage",
    "NaN origin": _sub('xyz="0.7 0 0"', 'xyz="nan 0 0"'),
    "inf origin": _sub('xyz="0.7 0 0"', 'xyz="inf 0 0"'),
    "origin 2 entries": _sub('xyz="0.7 0 0"', 'xyz="0.7 0"'),
    "origin 4 entries": _sub('xyz="0.7 0 0"', 'xyz="0.7 0 0 1"'),
    "origin text": _sub('xyz="0.7 0 0"', 'xyz="a b c"'),
    "zero axis": _sub('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'),
    "NaN axis": _sub('<axis xyz="0 0 1"/>', '<axis xyz="0 0 nan"/>'),
    "NaN rpy": _sub('rpy="0 0 0"', 'rpy="0 nan 0"'),
    "NaN limit": _sub('lower="-3"', 'lower="nan"'),
    "reversed limits": _sub('lower="-3" upper="3"', 'lower="3" upper="-3"'),
    "undeclared parent": _sub('<parent link="link1"/>', '<parent link="nowhere"/>'),
    "missing parent": _sub('<parent link="link1"/>', ""),
    "unknown joint type": _sub('type="continuous"', 'type="screwy"'),
    "a loop": _sub('<child link="link1"/>', '<child link="base_link"/>'),
}


def _text(rel):
    return (CORPUS / rel).read_text()


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def _raises_naming(fn, *names):
    with pytest.raises(ValueError) as err:
        fn()
    msg = str(err.value)
    assert any(n in msg for n in names), f"message does not name the file or value: {msg!r}"
    return msg


def test_the_valid_files_load():
    """The unmutated seeds load (the probes below cannot pass by rejecting everything)."""
    tmp = CORPUS
    cam = cg.vision.load_camera(str(tmp / "calibration/camera.yml"))
    assert np.isclose(cam.K[0, 0], 535.9) and cam.image_size == (640, 480)
    assert np.isclose(cg.vision.load_camera(str(tmp / "calibration/camera.xml")).K[0, 0], 535.9)
    assert np.isclose(cg.vision.load_camera(str(tmp / "camera_info/left.yaml")).K[0, 0], 535.9)
    assert np.isclose(cg.vision.StereoRig.load(str(tmp / "calibration/stereo.yml")).baseline, 0.12)
    ch = cg.Chain.from_urdf(str(tmp / "urdf/two_link.urdf"))
    assert ch.dof == 2 and np.allclose(ch.fk(np.zeros(2))[:3, 3], [1.1, 0, 0])  # l1 + l2 along x


@pytest.mark.parametrize("probe", list(CAMERA_YML))
def test_load_camera_yml(tmp_path, probe):
    p = _write(tmp_path, "c.yml", CAMERA_YML[probe](_text("calibration/camera.yml")))
    _raises_naming(lambda: cg.vision.load_camera(p), p)


@pytest.mark.parametrize("probe", list(CAMERA_XML))
def test_load_camera_xml(tmp_path, probe):
    p = _write(tmp_path, "c.xml", CAMERA_XML[probe](_text("calibration/camera.xml")))
    _raises_naming(lambda: cg.vision.load_camera(p), p)


@pytest.mark.parametrize("probe", list(ROS_YAML))
def test_load_camera_ros_camera_info(tmp_path, probe):
    p = _write(tmp_path, "r.yaml", ROS_YAML[probe](_text("camera_info/left.yaml")))
    _raises_naming(lambda: cg.vision.load_camera(p), p)


@pytest.mark.parametrize("probe", list(STEREO_YML))
def test_stereo_rig_load(tmp_path, probe):
    p = _write(tmp_path, "s.yml", STEREO_YML[probe](_text("calibration/stereo.yml")))
    _raises_naming(lambda: cg.vision.StereoRig.load(p), p)


@pytest.mark.parametrize("probe", list(ROS_YAML))
def test_stereo_rig_load_ros(tmp_path, probe):
    good = _write(tmp_path, "good.yaml", _text("camera_info/left.yaml"))
    p = _write(tmp_path, "l.yaml", ROS_YAML[probe](_text("camera_info/left.yaml")))
    _raises_naming(lambda: cg.vision.StereoRig.load_ros(p, good), p, good)


@pytest.mark.parametrize("loader", ["load_camera", "StereoRig.load", "StereoRig.load_ros", "Chain.from_urdf",
                                    "FittedArm5.from_urdf", "FittedPanTilt.from_urdf", "load_map", "read_image",
                                    "read_video"])
def test_missing_file(tmp_path, loader):
    p = str(tmp_path / "does_not_exist.yml")
    fn = {"load_camera": lambda: cg.vision.load_camera(p), "StereoRig.load": lambda: cg.vision.StereoRig.load(p),
          "StereoRig.load_ros": lambda: cg.vision.StereoRig.load_ros(p, p),
          "Chain.from_urdf": lambda: cg.Chain.from_urdf(p), "FittedArm5.from_urdf": lambda: cg.ik.FittedArm5.from_urdf(p),
          "FittedPanTilt.from_urdf": lambda: cg.ik.FittedPanTilt.from_urdf(p),
          "load_map": lambda: cg.workspace.load_map(p), "read_image": lambda: cg.vision.read_image(p),
          "read_video": lambda: cg.vision.read_video(p)}[loader]
    _raises_naming(fn, p)


@pytest.mark.parametrize("probe", list(URDF))
def test_urdf_file_and_string(tmp_path, probe):
    text = URDF[probe](_text("urdf/two_link.urdf"))
    p = _write(tmp_path, "u.urdf", text)
    _raises_naming(lambda: cg.Chain.from_urdf(p), "URDF")
    _raises_naming(lambda: cg.Chain.from_urdf_string(text), "URDF")
    _raises_naming(lambda: cg.ik.FittedArm5.from_urdf_string(text), "URDF")


def test_urdf_unknown_tip_and_foreign_family():
    ur = _text("urdf/two_link.urdf")
    _raises_naming(lambda: cg.Chain.from_urdf_string(ur, tip="nowhere"), "nowhere")
    _raises_naming(lambda: cg.ik.FittedArm5.from_urdf_string(ur), "5 revolute")
    _raises_naming(lambda: cg.ik.FittedPanTilt.from_urdf_string(ur), "max_angle")


@pytest.mark.parametrize("probe", ["empty", "garbage", "truncated", "foreign npz"])
def test_load_map(tmp_path, probe):
    m = cg.workspace.capability_map(cg.Arm5(), [(0, 0, 0), (0.2, 0.2, 0.2)], 0.1, 2, progress=False)
    good = m.save(str(tmp_path / "m.npz"))
    back = cg.workspace.load_map(good)  # the valid file loads, with the same verdicts
    assert np.array_equal(back.verdict, m.verdict)
    p = tmp_path / "bad.npz"
    if probe == "empty":
        p.write_bytes(b"")
    elif probe == "garbage":
        p.write_bytes(b"garbage")
    elif probe == "truncated":
        b = pathlib.Path(good).read_bytes()
        p.write_bytes(b[: len(b) // 2])
    else:
        np.savez(p, a=np.zeros(3))
    _raises_naming(lambda: cg.workspace.load_map(str(p)), str(p))


@pytest.mark.parametrize("probe", ["empty", "garbage"])
def test_read_image_and_video(tmp_path, probe):
    p = tmp_path / "bad.png"
    p.write_bytes(b"" if probe == "empty" else b"garbage\x00\x01")
    _raises_naming(lambda: cg.vision.read_image(str(p)), str(p))
    _raises_naming(lambda: cg.vision.read_video(str(p)), str(p))


def test_save_camera_to_a_missing_directory(tmp_path):
    p = str(tmp_path / "no" / "such" / "dir" / "c.yml")
    _raises_naming(lambda: cg.vision.save_camera(cg.control.default_camera(), p), p)
