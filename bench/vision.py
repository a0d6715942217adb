"""Vision benchmarks: ratios against OpenCV measured in the same run.

No Python cv2 is installed, so the C++ program cpp/bench/bench_vision.cpp
times cgakin against cv::triangulatePoints and cv::BackgroundSubtractorMOG2;
this script runs it, prints the ratios, and times the Python bindings.

    python bench/vision.py [--build build/dev]
"""
import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def cpp_ratios(build):
    exe = ROOT / build / "bench_vision"
    if not exe.exists():
        print(f"{exe} not built; skipping the C++ comparison", file=sys.stderr)
        return
    out = subprocess.run([str(exe), "--benchmark_format=json", "--benchmark_min_time=0.3"],
                         check=True, capture_output=True, text=True).stdout
    rate = {b["name"]: b["items_per_second"] for b in json.loads(out)["benchmarks"]}
    tri, ref = rate["BM_Triangulate_cgakin/100000"], rate["BM_Triangulate_cvTriangulatePoints/100000"]
    print(f"triangulation  cgakin {tri / 1e6:8.1f} M points/s   cv::triangulatePoints {ref / 1e6:6.2f} M/s   ratio {tri / ref:6.1f}x")
    for arg, label in (("0", "grey"), ("1", "BGR ")):
        ours, mog = rate[f"BM_Tracker_cgakin/{arg}"], rate[f"BM_Tracker_MOG2/{arg}"]
        print(f"tracker {label}   cgakin {ours:8.0f} fps            MOG2 (1 thread) {mog:8.0f} fps    ratio {ours / mog:6.1f}x")


def python_timings():
    from cgakin import vision as cv

    K = np.array([[535.9, 0, 342.3], [0, 535.9, 235.6], [0, 0, 1]])
    rig = cv.StereoRig.from_opencv(K, None, K, None, np.eye(3), [-0.0836, 0, 0])
    rng = np.random.default_rng(0)
    z = rng.uniform(0.5, 3.5, 100_000)
    X = np.stack([rng.uniform(-0.4, 0.4, z.size) * z, rng.uniform(-0.3, 0.3, z.size) * z, z], axis=1)
    uvl, uvr = rig.left.project(X), rig.right.project(X)
    reps = 20
    t0 = time.perf_counter()
    for _ in range(reps):
        rig.triangulate(uvl, uvr)
    dt = (time.perf_counter() - t0) / reps
    print(f"python rig.triangulate(100k)  {X.shape[0] / dt / 1e6:6.1f} M points/s")
    frames = [np.ascontiguousarray(rng.integers(0, 255, (480, 640), dtype=np.uint8)) for _ in range(16)]
    t = cv.CentroidTracker(10, 20, 2000)
    t0 = time.perf_counter()
    for i in range(400):
        t.update(frames[i % 16])
    print(f"python CentroidTracker.update 640x480 grey  {400 / (time.perf_counter() - t0):7.0f} fps")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build/dev")
    args = ap.parse_args()
    cpp_ratios(args.build)
    python_timings()
