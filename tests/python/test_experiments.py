"""python -m cgakin.experiments: the pantilt experiment writes its figures and
numbers (small images, two scenarios, to stay fast), and its acquisition runs
(a target in one image, in neither) theirs."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from cgakin.experiments import EXPERIMENTS, make_simulator
from cgakin.experiments.__main__ import main

import matplotlib.image  # noqa: E402  the cgakin[plot] extra (requirements-dev.txt): a missing one fails


def test_pantilt_writes_figures_and_numbers(tmp_path, capsys):
    out = tmp_path / "pantilt"
    rc = main(["pantilt", "--out", str(out), "--image-scale", "0.25", "--scenarios", "static,figure8_noisy",
               "--no-acquisition"])
    assert rc == 0
    assert not (out / "acquisition.png").exists()
    assert capsys.readouterr().out.strip().splitlines()[-1] == str(out.resolve())
    for name in ("focus_xyz.png", "pixel_error.png", "frames.png", "lag.png"):
        img = matplotlib.image.imread(str(out / name))
        assert img.ndim == 3 and img.shape[0] > 300 and img.shape[1] > 500 and np.std(img) > 0.05, name
    with open(out / "results.json") as f:
        r = json.load(f)
    assert r["experiment"] == "pantilt" and r["sim"] == "renderer"
    assert r["settings"]["image_size"] == [160, 120] and r["settings"]["focal_px"] == 150.0
    assert set(r["scenarios"]) == {"static", "figure8_noisy"} and "acquisition" not in r
    for law in ("feedback", "pseudo_inverse", "ibvs"):
        s = r["scenarios"]["static"][law]
        # e0 = 27 px, (1 - k dt)^n with k dt = 0.32: 9 steps; 15 with margin
        assert s["steps_to_fixate"] is not None and s["steps_to_fixate"] <= 15, (law, s)
        assert s["final_error_px"] < 1.0 and s["rms_error_px"] < 1.0
        m = r["scenarios"]["figure8_noisy"][law]
        assert m["steps"] == 150 and 100 < m["frames_with_target"] < 150  # 10 % dropped
        assert m["status_counts"]["no_target"] == 150 - m["frames_with_target"]
        assert m["smoothness"]["joint_rad2"] < 0.5 * m["smoothness"]["measured_joint_rad2"]
        assert all(0 < p <= 2.0 + 1e-12 for p in m["peak_rate"])  # the rate bound
    fb = r["scenarios"]["figure8_noisy"]["feedback"]["smoothness"]
    assert fb["focus_m2"] < 0.2 * fb["measured_m2"]  # the 3-DOF law's smooth focus of attention
    # the feed-forward of the Kalman filter's velocity: a third of the lag (noisy, coasting) or better
    noisy = r["scenarios"]["figure8_noisy"]
    for law in ("feedback_ff", "pseudo_inverse_ff"):
        assert noisy[law]["rms_error_px"] < 0.5 * noisy["feedback_coast"]["rms_error_px"], (law, noisy[law])
    assert "feedback_ff" not in r["scenarios"]["static"]


def test_pantilt_acquisition_writes_figure_and_numbers(tmp_path):
    out = tmp_path / "acq"
    assert main(["pantilt", "--out", str(out), "--image-scale", "0.25", "--scenarios", "static",
                 "--no-paper-tracker"]) == 0
    img = matplotlib.image.imread(str(out / "acquisition.png"))
    assert img.ndim == 3 and img.shape[0] > 600 and img.shape[1] > 900 and np.std(img) > 0.05
    with open(out / "results.json") as f:
        acq = json.load(f)["acquisition"]
    a, paper, b = (acq["cases"][n] for n in ("one_image", "one_image_paper_loop", "neither_image"))
    # (a) the target in one image only: acquired, then tracked; < 1 px from step 16 (e0 = 80 px); 30 with margin
    assert sum(a["visible_at_start"]) == 1 and a["phase_steps"]["acquiring"] >= 1
    assert a["steps_to_fixate"] is not None and a["steps_to_fixate"] <= 30 and a["final_error_px"] < 1.0
    assert a["handovers"][0]["from"] == "acquiring" and a["handovers"][-1]["to"] == "tracking"
    # the paper's loop from the same start holds for ever
    assert paper["phase_steps"]["holding"] == paper["steps"] and paper["steps_to_fixate"] is None
    assert paper["final_error_px"] > 10.0 and paper["max_rate_change"] == 0.0
    # (b) in neither image, 1 rad of pan away: the spiral finds it (27 steps), < 1 px from step 45; 100 with margin
    assert not any(b["visible_at_start"]) and 0 < b["phase_steps"]["searching"] < 100
    assert b["steps_to_fixate"] is not None and b["steps_to_fixate"] <= 100 and b["final_error_px"] < 1.0
    assert [x["from"] for x in b["handovers"]][0] == "searching" and b["handovers"][-1]["to"] == "tracking"
    # the hand-overs fade in: a step of at most 1/(N + 1) = 1/6 of the jump, well below the rate bound 2 rad/s
    assert b["max_rate_change_at_handover"] < 0.5 and a["max_rate_change_at_handover"] < 0.5


def test_cli_module_help_and_errors(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    r = subprocess.run([sys.executable, "-m", "cgakin.experiments", "pantilt", "--help"], capture_output=True,
                       text=True, env=env, timeout=120)
    assert r.returncode == 0 and "--sim" in r.stdout and "--out" in r.stdout
    r = subprocess.run([sys.executable, "-m", "cgakin.experiments", "pantilt", "--out", str(tmp_path),
                        "--scenarios", "spiral"], capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 2 and "spiral" in r.stderr
    assert "pantilt" in EXPERIMENTS
    with pytest.raises(ValueError, match="--sim"):
        make_simulator("gazebo", None)
