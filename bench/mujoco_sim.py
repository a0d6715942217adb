"""Render both head cameras and step MuJoCo's physics to the next camera frame.

Usage: MUJOCO_GL=egl python bench/mujoco_sim.py [--size 640x480] [--frames 100] [--rate 50] [--antialias 0]
Prints the mean and percentiles of one frame (render left + right as grey
images, then step(head_rates, 1/rate)) and of each part, wall-clock, and the
process's CPU time per frame (Mesa's llvmpipe renders on every CPU: on a shared
machine the wall time grows with the load, the CPU time much less).
"""
import argparse
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

from cgakin.sim import Circle  # noqa: E402
from cgakin.sim_mujoco import MujocoSim, SceneConfig, default_camera  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="640x480")
    ap.add_argument("--frames", type=int, default=100)
    ap.add_argument("--rate", type=float, default=50.0, help="camera rate, Hz")
    ap.add_argument("--antialias", type=int, default=None, help="MSAA samples (default: SceneConfig's)")
    args = ap.parse_args()
    W, H = (int(v) for v in args.size.lower().split("x"))
    cfg = SceneConfig(camera=default_camera((W, H)))
    if args.antialias is not None:
        cfg.antialias = args.antialias
    sim = MujocoSim(target=Circle((0.0, 0.35, 1.0), 0.1, 4.0), config=cfg, frame_rate=args.rate)
    rates = np.array([0.3, -0.2])
    for _ in range(5):  # warm-up (context, textures)
        sim.render()
        sim.step(rates)
    t_render, t_step, t_frame, cpu = [], [], [], []
    for _ in range(args.frames):
        c0 = time.process_time()
        t0 = time.perf_counter()
        sim.render()
        t1 = time.perf_counter()
        sim.step(rates)
        t2 = time.perf_counter()
        cpu.append(time.process_time() - c0)
        t_render.append(t1 - t0)
        t_step.append(t2 - t1)
        t_frame.append(t2 - t0)
    ms = lambda v: 1e3 * np.asarray(v)  # noqa: E731
    n_phys = round(sim.frame_dt / sim.timestep)
    print(f"MuJoCo {__import__('mujoco').__version__}, MUJOCO_GL={os.environ['MUJOCO_GL']}, {W}x{H}, "
          f"MSAA {cfg.antialias}, camera {args.rate:g} Hz, physics {1 / sim.timestep:g} Hz ({n_phys} steps per frame), "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    for name, v in (("render both cameras (grey)", t_render), ("step to the next frame", t_step),
                    ("render + step (one frame)", t_frame)):
        v = ms(v)
        print(f"  {name:28s} mean {v.mean():7.2f} ms   median {np.median(v):7.2f}   p95 {np.percentile(v, 95):7.2f}")
    c = ms(cpu)
    # CPU time of the process (all of llvmpipe's threads): what a frame costs when the CPUs are not shared
    print(f"  {'CPU time of one frame':28s} mean {c.mean():7.2f} ms   median {np.median(c):7.2f}")
    sim.close()


if __name__ == "__main__":
    main()
