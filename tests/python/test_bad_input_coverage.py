"""Bad input, the bookkeeping: every public name is swept by test_bad_input.py /
test_bad_input_files.py or listed here with its reason; the Chain joint arguments are typed in
the stubs; the experiments' command line rejects bad options before running."""
from __future__ import annotations

import pytest

import cgakin as cg
import cgakin.workspace  # noqa: F401
from test_bad_input import BAD, SWEEP
from test_bad_input_more import BAD as BAD_MORE
from test_bad_input_ik7 import BAD as BAD_IK7
from test_bad_input_hand_eye import BAD as BAD_HE
from test_bad_input_target_pose import BAD as BAD_TP
from test_bad_input_servo import BAD as BAD_SERVO
from test_bad_input_kalman import BAD as BAD_KALMAN
from test_bad_input_servo_loop import BAD as BAD_SERVO_LOOP


# ---------------------------------------------------------------- coverage of the public names
# Every public name of cgakin and of each submodule's __all__ is swept (test_bad_input.py: SWEEP or BAD,
# keyed by the name before its first "." or space), probed by the file tests
# (tests/python/test_bad_input_files.py: FILE_ENTRY_POINTS), or listed here with the reason.
_RESULT = "a result type: built by the library, its fields are outputs"
NOT_SWEPT = {
    **{n: "a constant blade (a Multivector value, no argument)" for n in
       ("E", "I", "e0", "e1", "e2", "e3", "einf", "em", "ep", "scalar")},
    **{n: "a constant (status codes / verdict names)" for n in
       ("OK", "PARALLEL", "BEHIND", "REACH_VERDICTS", "STATUSES", "PHASES", "SERVO_STATUSES")},
    **{n: _RESULT for n in
       ("Centroid", "Decomposition", "FitReport", "IkBatch", "IkBranches", "IkResult", "LineClosestPoints", "Meet",
        "PolishedBranches", "Screw", "StereoTrack", "TriangulationResult", "ControlResult", "CircleFrame",
        "GraspingCircle", "GripperCircle", "ErrorMotor", "ErrorMotorConstruction", "GraspStep", "GraspRun", "TaskPath",
        "TouchTask", "WeldTask", "SphereTask", "CapabilityMap", "HandEyeResult", "TargetPose",
        "ServoResult")},
    "StereoCalibration": _RESULT + "; its producer StereoRig.calibrate is probed in BAD",
    "to_opns": "total: the dual of any multivector is defined (the zero maps to the zero)",
    "to_ipns": "total: the dual of any multivector is defined (the zero maps to the zero)",
    "default_camera": "no arguments",
}
_MODULES = ("geometry", "kinematics", "ik", "vision", "control", "manipulation", "workspace")


def _public_names():
    import types
    names = {(n, "cgakin") for n in dir(cg) if not n.startswith("_")
             and not isinstance(getattr(cg, n), types.ModuleType)}
    for m in _MODULES:
        names |= {(n, f"cgakin.{m}") for n in getattr(cg, m).__all__}
    return names


def _swept_names():
    import re
    from test_bad_input_files import FILE_ENTRY_POINTS
    tables = list(SWEEP) + list(BAD) + list(BAD_MORE) + list(BAD_IK7) + list(BAD_HE) + list(BAD_TP) + list(BAD_SERVO)
    tables += list(BAD_KALMAN)
    tables += list(BAD_SERVO_LOOP)
    return {re.split(r"[ .]", k)[0] for k in tables} | set(FILE_ENTRY_POINTS)


def test_every_public_name_is_swept_or_listed():
    """A new public callable (or constant) fails here until it is in the sweep or NOT_SWEPT."""
    swept = _swept_names()
    missing = sorted(f"{mod}.{n}" for n, mod in _public_names() if n not in swept and n not in NOT_SWEPT)
    assert not missing, f"public names neither swept nor listed in NOT_SWEPT: {missing}"
    public = {n for n, _ in _public_names()}
    assert not (set(NOT_SWEPT) - public), f"NOT_SWEPT lists names that are not public: {set(NOT_SWEPT) - public}"
    assert not (set(NOT_SWEPT) & swept), f"swept names also listed as not swept: {set(NOT_SWEPT) & swept}"


def test_the_coverage_check_fails_for_a_new_name(monkeypatch):
    """The check above is not vacuous: a new public function makes it fail."""
    monkeypatch.setattr(cg.geometry, "__all__", cg.geometry.__all__ + ["brand_new_function"], raising=True)
    monkeypatch.setattr(cg.geometry, "brand_new_function", lambda x: x, raising=False)
    with pytest.raises(AssertionError, match="brand_new_function"):
        test_every_public_name_is_swept_or_listed()


def test_chain_joint_arguments_are_typed_in_the_stubs():
    """The q / Q of every Chain method shows as a float64 array-like in the stubs, not typing.Any."""
    import pathlib
    import re
    stub = (pathlib.Path(cg.__file__).resolve().parent / "_core" / "__init__.pyi").read_text()
    body = stub.split("class Chain:")[1].split("\nclass ")[0]
    defs = re.findall(r"def (\w+)\(self, ([qQ]): (typing\.Annotated\[[^\]]*\]|[\w.]+)", body)
    assert len(defs) >= 9, defs
    for name, arg, ann in defs:
        assert ann.strip() == "typing.Annotated[numpy.typing.ArrayLike, numpy.float64]", (name, arg, ann)


# ---------------------------------------------------------------- the experiments' command line
# python -m cgakin.experiments NAME [options]: each bad option exits 2 with "error: ..." naming
# the option or the value, before any experiment runs (the valid runs: tests/python/test_experiments*.py).
CLI_BAD = [
    (["capability", "--voxel", "nan"], "--voxel"), (["capability", "--voxel", "-1"], "voxel"),
    (["capability", "--directions", "0"], "directions"), (["capability", "--samples", "-1"], "--samples"),
    (["capability", "--dask", "-2"], "--dask"),
    (["grasp", "--starts", "-1"], "--starts"), (["grasp", "--max-steps", "-1"], "--max-steps"),
    (["grasp", "--dt", "nan"], "--dt"), (["pantilt", "--gain", "nan"], "gain"), (["pantilt", "--dt", "0"], "dt"),
    (["pantilt", "--max-rate", "-1"], "rate"), (["pantilt", "--image-scale", "0"], "--image-scale"),
    (["pantilt", "--scenarios", "bogus"], "bogus"), (["touch", "--image-scale", "nan"], "--image-scale"),
    (["weld", "--image-scale", "-1"], "--image-scale"), (["sphere", "--image-scale", "inf"], "--image-scale"),
    (["hand_eye", "--trials", "0"], "--trials"), (["hand_eye", "--views", "2"], "--views"),
    (["touch", "--robot", "ur5", "--views", "2"], "--views"), (["touch", "--robot", "ur5", "--image-scale", "2"], "--image-scale"),
    (["touch", "--robot", "ur5", "--urdf", "/no/such.urdf"], "--urdf"),
]


@pytest.mark.parametrize("argv,named", CLI_BAD, ids=[" ".join(a) for a, _ in CLI_BAD])
def test_experiments_cli_bad_option(argv, named, tmp_path, capsys):
    from cgakin.experiments.__main__ import main
    assert main(argv + ["--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and named in err, err
    assert not any(tmp_path.iterdir()), "an experiment wrote output before rejecting its options"


def test_experiments_cli_unknown_experiment(capsys):
    from cgakin.experiments.__main__ import main
    with pytest.raises(SystemExit) as e:
        main(["bogus"])
    assert e.value.code == 2 and "bogus" in capsys.readouterr().err
