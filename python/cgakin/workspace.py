"""cgakin.workspace: capability maps -- where a robot reaches, and in how many directions.

A capability map (Zacharias et al. 2007; the ROS package Reuleaux) is a voxel grid of
the workspace with a set of tool directions per voxel; the *reachability index* of a
voxel is the fraction of the IK problems at its centre (one per direction, or per
direction and roll) that have a solution within the joint limits.

:func:`capability_map` computes it for

* an :class:`cgakin.Arm5` -- closed form: the tool line (position p_t = voxel centre,
  tool direction l_t = the direction, from the wrist p2 towards p_t) by
  ``Arm5.ik_batch(match_plane=False)`` for every direction; the position-only
  verdict of section 8.1 (unreachable / tangent / circle / sphere, joint limits
  ignored) per voxel by the batch reachability.  Voxels whose position verdict is
  unreachable are not sent to the IK (``prune``: no direction can reach them);
* a :class:`cgakin.PanTilt` -- closed form, one problem per voxel (fixating the
  centre; the optical axis direction is fixed by the target, so there are no
  directions); the verdict is the IK's;
* a :class:`cgakin.ik.UrArm`, :class:`cgakin.ik.OpwArm`, :class:`cgakin.ik.SrsArm` or a
  chain fitted by :func:`cgakin.ik.for_chain` -- closed form by spheres: a full pose
  per direction and roll (tool z axis = the direction), every branch by ``ik_batch``; a
  pose counts when a branch is within the limits (an SRS arm: at some arm angle, by
  its exact arm-angle intervals); ``ik_counts`` by IK verdict;
* any :class:`cgakin.Chain` -- numerical IK (``Chain.ik``: damped least squares,
  limits honoured, random restarts seeded by the problem's global number, so every
  run gives the same map).  With dof >= 6 a full pose per direction and roll (tool z
  axis = the direction); with dof < 6 the position only (one problem per voxel).
  Slower; the map's ``method`` says ``"numerical"``.

The work is cut into blocks of voxels.  Locally the blocks run on a thread pool (the
batch IK calls release the GIL); with ``client=`` a ``dask.distributed.Client`` the
robot is pickled to the workers, the blocks run there and are gathered in order.
Every voxel's answer depends only on the voxel and the robot, so both give the same
map, bit for bit.  Maps save to ``.npz`` (or a ``.zarr`` folder when zarr is
installed) with the robot's parameters and the code version in the metadata.
"""
from __future__ import annotations

import json
import math
import os
import zipfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from . import _workspace_arms as _arms
from ._arrays import count as _count, real_array

__all__ = ["CapabilityMap", "capability_map", "fibonacci_directions", "load_map", "estimate_bytes"]

#: bytes per voxel of a map's arrays (index float64, counts int32, verdict int8)
_BYTES_PER_VOXEL = 8 + 4 + 1
#: working bytes per IK problem in flight (poses, slot solutions, flags of ik_batch)
_BYTES_PER_PROBLEM = 16 * 8 + 8 * 5 * 8 + 2 * 8 + 3 * 4 + 8
#: IK problems in flight per worker thread (bounds the working memory)
_CALL_PROBLEMS = 1 << 15
_VERDICTS = ("unreachable", "tangent", "circle", "sphere", "singular_base_axis")


def fibonacci_directions(n: int) -> np.ndarray:
    """n unit vectors (n,3) evenly covering the sphere (Fibonacci lattice: equal-area
    latitude bands z_i = 1 - (2i+1)/n, longitudes stepped by the golden angle)."""
    n = _count(n, "directions (a count)", 1)
    i = np.arange(n, dtype=float)
    z = 1.0 - (2.0 * i + 1.0) / n
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = i * (math.pi * (3.0 - math.sqrt(5.0)))
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def _frames(directions: np.ndarray, rolls: int) -> np.ndarray:
    """Rotations (D*rolls,3,3) whose z column is the direction, x turned about it by the roll."""
    out = []
    for d in directions:
        a = np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        x0 = np.cross(a, d)
        x0 /= np.linalg.norm(x0)
        y0 = np.cross(d, x0)
        for k in range(rolls):
            t = 2.0 * math.pi * k / rolls
            x = math.cos(t) * x0 + math.sin(t) * y0
            out.append(np.column_stack([x, np.cross(d, x), d]))
    return np.array(out).reshape(-1, 3, 3)


def _available_bytes() -> int:
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:  # pragma: no cover - not Linux
        pass
    return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_AVPHYS_PAGES"))


def estimate_bytes(voxels: int, workers: int = 1) -> int:
    """Memory a map of `voxels` voxels needs on this process: its arrays plus the IK
    calls in flight (one per worker thread)."""
    return _count(voxels, "voxels") * _BYTES_PER_VOXEL + _count(workers, "workers", 1) * _CALL_PROBLEMS * _BYTES_PER_PROBLEM


def _size(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"):
        if n < 1024 or unit == "EiB":
            return f"{n:.1f} {unit}"
        n /= 1024.0
    return ""  # pragma: no cover


@dataclass
class CapabilityMap:
    """A capability map: the grid, the reachability index per voxel, the verdicts.

    Grid: voxel centres ``origin + (i + 1/2) voxel`` for i < ``shape`` on each axis
    (metres, or the robot's length unit).  ``index`` (nx,ny,nz) float64 in [0, 1]: the
    fraction of the ``problems_per_voxel`` IK problems of the voxel with a solution
    within the limits (``reached`` / problems_per_voxel); ``reached`` (nx,ny,nz) int32.
    ``verdict`` (nx,ny,nz) int8: per voxel the reach code (indices into
    ``verdict_names``) of the section 8.1 position verdict (Arm5) or of the IK
    (PanTilt); -1 for a numerical chain.  ``verdict_counts``: voxels per verdict (Arm5,
    PanTilt) or IK problems converged / not converged (Chain).  ``ik_counts``: IK
    problems per IK verdict (closed form), with ``"pruned"`` the problems not solved
    because the position alone is unreachable.  ``directions`` (D,3), ``rolls``,
    ``method`` ("closed-form" / "numerical"), ``mode`` ("tool line", "pose",
    "position", "fixation"), ``robot`` (the robot's parameters), ``version``.
    """

    origin: np.ndarray
    voxel: float
    shape: tuple
    directions: np.ndarray
    rolls: int
    index: np.ndarray
    reached: np.ndarray
    verdict: np.ndarray
    verdict_counts: dict
    ik_counts: dict
    method: str
    mode: str
    robot: dict
    version: str
    verdict_names: tuple = _VERDICTS
    extra: dict = field(default_factory=dict)

    @property
    def problems_per_voxel(self) -> int:
        return 1 if self.mode in ("position", "fixation") else len(self.directions) * self.rolls

    @property
    def axes(self):
        """The voxel-centre coordinates (x (nx,), y (ny,), z (nz,))."""
        return tuple(_axis(self.origin[k], self.voxel, self.shape[k]) for k in range(3))

    def centres(self) -> np.ndarray:
        """All voxel centres (nx*ny*nz, 3), in the order of ``index.ravel()``."""
        return _centres(self.origin, self.voxel, self.shape, 0, int(np.prod(self.shape)))

    def voxel_of(self, points) -> np.ndarray:
        """Integer voxel indices (N,3) of points (N,3); -1 rows for points outside the grid."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        ijk = np.floor((p - self.origin) / self.voxel).astype(np.int64)
        inside = np.all((ijk >= 0) & (ijk < np.array(self.shape)), axis=1)
        ijk[~inside] = -1
        return ijk

    def save(self, path: str) -> str:
        """Write the map to `path`: ``.npz`` (numpy), or ``.zarr`` (a zarr group, if zarr is
        installed).  The metadata (JSON) holds the robot's parameters and the code version."""
        meta = dict(voxel=self.voxel, shape=list(self.shape), rolls=self.rolls, method=self.method, mode=self.mode,
                    robot=self.robot, version=self.version, verdict_counts=self.verdict_counts,
                    ik_counts=self.ik_counts, verdict_names=list(self.verdict_names), extra=self.extra)
        arrays = dict(origin=self.origin, directions=self.directions, index=self.index, reached=self.reached,
                      verdict=self.verdict)
        if str(path).endswith(".zarr"):
            zarr = _zarr()
            g = zarr.open_group(str(path), mode="w")
            for k, v in arrays.items():
                g.create_array(k, data=v) if hasattr(g, "create_array") else g.array(k, v)
            g.attrs["cgakin_capability_map"] = json.dumps(meta)
            return str(path)
        np.savez_compressed(path, meta=np.array(json.dumps(meta)), **arrays)
        return str(path) if str(path).endswith(".npz") else str(path) + ".npz"


def _zarr():
    try:
        import zarr
    except ImportError as exc:
        raise ValueError("a .zarr map needs zarr: pip install zarr (or save to .npz)") from exc
    return zarr


def load_map(path: str) -> CapabilityMap:
    """Read a map written by :meth:`CapabilityMap.save` (.npz or .zarr).  ValueError naming
    the path for a missing, empty, truncated or foreign file, or one without a map's keys."""
    try:
        return _load_map(path)
    except (OSError, EOFError, KeyError, TypeError, ValueError, zipfile.BadZipFile) as e:
        # np.load's own errors said "No data left in file" (EOFError) or suggested allow_pickle
        raise ValueError(f"capability map file {str(path)!r}: not a readable map written by "
                         f"CapabilityMap.save ({type(e).__name__}: {e})") from None


def _load_map(path):
    if str(path).endswith(".zarr"):
        g = _zarr().open_group(str(path), mode="r")
        meta = json.loads(g.attrs["cgakin_capability_map"])
        arrays = {k: np.asarray(g[k]) for k in ("origin", "directions", "index", "reached", "verdict")}
    else:
        with np.load(path, allow_pickle=False) as f:
            meta = json.loads(str(f["meta"]))
            arrays = {k: f[k] for k in ("origin", "directions", "index", "reached", "verdict")}
    return CapabilityMap(arrays["origin"], float(meta["voxel"]), tuple(meta["shape"]), arrays["directions"],
                         int(meta["rolls"]), arrays["index"], arrays["reached"], arrays["verdict"],
                         meta["verdict_counts"], meta["ik_counts"], meta["method"], meta["mode"], meta["robot"],
                         meta["version"], tuple(meta["verdict_names"]), meta.get("extra", {}))


def _axis(lo: float, voxel: float, n: int) -> np.ndarray:
    return lo + (np.arange(n) + 0.5) * voxel


def _centres(origin, voxel, shape, start, stop) -> np.ndarray:
    """Centres of the flat (C-order) voxel numbers [start, stop)."""
    flat = np.arange(start, stop, dtype=np.int64)
    i, rest = np.divmod(flat, shape[1] * shape[2])
    j, k = np.divmod(rest, shape[2])
    return np.column_stack([origin[0] + (i + 0.5) * voxel, origin[1] + (j + 0.5) * voxel,
                            origin[2] + (k + 0.5) * voxel])


def _grid(bounds, voxel):
    try:
        if isinstance(voxel, (str, bytes, np.str_)):
            raise TypeError  # float("0.1") would parse it silently
        v = float(voxel)
    except (TypeError, ValueError):
        raise ValueError(f"voxel: expected a positive length, got {voxel!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"voxel: expected a positive finite length, got {voxel!r}")
    b = real_array(bounds, "bounds")
    if b.shape != (2, 3):
        raise ValueError(f"bounds: expected [(xmin, ymin, zmin), (xmax, ymax, zmax)] of shape (2,3), got shape {b.shape}")
    if not np.all(np.isfinite(b)):
        raise ValueError(f"bounds: expected finite numbers, got {b.tolist()}")
    if np.any(b[1] <= b[0]):
        k = int(np.argmax(b[1] <= b[0]))
        raise ValueError(f"bounds: empty along {'xyz'[k]} (min {b[0, k]} >= max {b[1, k]}); expected min < max on every axis")
    # a voxel per started voxel length (a tiny relative slack so that an exact multiple is not rounded up)
    shape = tuple(int(max(1, math.ceil((b[1, k] - b[0, k]) / v * (1 - 1e-12)))) for k in range(3))
    return b[0].copy(), v, shape


def _robot_kind(robot):
    from ._core import Chain
    from .ik import Arm5, PanTilt

    if isinstance(robot, Arm5):
        return "arm5"
    if isinstance(robot, PanTilt):
        return "pantilt"
    if isinstance(robot, Chain):
        return "chain"
    if _arms.is_pose_arm(robot):
        return "pose_arm"
    raise ValueError(f"robot: expected a cgakin Arm5, PanTilt, UrArm, OpwArm, SrsArm, ChainIk or Chain, got "
                     f"{type(robot).__name__}")


def _robot_params(robot, kind) -> dict:
    if kind == "arm5":
        lo, hi = robot.limits
        return dict(type="Arm5", d0=robot.d0, h=robot.h, d1=robot.d1, d2=robot.d2, d3=robot.d3,
                    lower=lo.tolist(), upper=hi.tolist())
    if kind == "pantilt":
        core = robot._core
        return dict(type="PanTilt", h=robot.h, d2=robot.d2, lower=list(core.lower), upper=list(core.upper))
    if kind == "pose_arm":
        return _arms.params(robot)
    return dict(type="Chain", dof=robot.dof, base=robot.base, tip=robot.tip, joint_names=list(robot.joint_names),
                joint_types=list(robot.joint_types), lower=robot.lower.tolist(), upper=robot.upper.tolist(),
                home_lines=[L.to_array().tolist() for L in robot.home_lines], home_lines_basis="null: e1 e2 e3 e0 einf",
                home_pose=robot.home_pose.tolist())


# ----------------------------------------------------------------------------- the block kernels

def _solve_block(robot, kind, spec, start, stop):
    """(reached int32 (n,), verdict int8 (n,), ik code counts int64 (6,), converged int64)
    of the flat voxels [start, stop).  spec: origin, voxel, shape, frames, problems, options."""
    c = _centres(spec["origin"], spec["voxel"], spec["shape"], start, stop)
    if kind == "arm5":
        return _block_arm5(robot, c, spec)
    if kind == "pantilt":
        b = robot.ik_batch(c)
        ok = (b.valid & b.within_limits).any(axis=1)
        codes = np.bincount(b.reach_code, minlength=6)[:6].astype(np.int64)
        return ok.astype(np.int32), b.reach_code.astype(np.int8), codes, 0
    if kind == "pose_arm":
        return _arms.block(robot, c, spec["frames"])
    return _block_chain(robot, c, spec, start)


def _block_arm5(arm, c, spec):
    """Arm5: the compiled kernel Arm5Core.capability (GIL released) -- per voxel centre the
    section 8.1 verdict and the count of tool frames whose tool line ik_pose reaches within
    the limits: the answers of Arm5.ik_batch(poses, match_plane=False), without the
    (n*D,4,4) poses and (n*D,8,5) solutions (see _block_arm5_by_ik_batch, its test twin)."""
    reached, verdict, codes = arm._core.capability(c, spec["frames"], spec["prune"])
    return reached, verdict, codes, 0


def _block_arm5_by_ik_batch(arm, c, spec):
    """The same block through the public Arm5.ik_batch (slower: the test's reference)."""
    n = len(c)
    verdict, _ = arm._core.reachability_batch(c)
    verdict = verdict.astype(np.int8)
    reached = np.zeros(n, np.int32)
    codes = np.zeros(6, np.int64)
    F = spec["frames"]
    D = len(F)
    live = np.flatnonzero(verdict != 0) if spec["prune"] else np.arange(n)
    codes[5] = (n - len(live)) * D
    for i in live:
        P = np.zeros((D, 4, 4))
        P[:, :3, :3] = F
        P[:, :3, 3] = c[i]
        P[:, 3, 3] = 1.0
        b = arm.ik_batch(P, match_plane=False)
        reached[i] = np.count_nonzero((b.valid & b.within_limits).any(axis=1))
        codes[:5] += np.bincount(b.reach_code, minlength=5)[:5]
    return reached, verdict, codes, 0


def _block_chain(chain, c, spec, start):
    F, P, opt = spec["frames"], spec["problems"], spec["options"]
    reached = np.zeros(len(c), np.int32)
    converged = 0
    lo, hi = chain.lower, chain.upper
    T = np.eye(4)
    for v in range(len(c)):
        for k in range(P):
            seed = spec["seed"] + (start + v) * P + k  # the problem's global number: any blocking, same answer
            if P == 1 and spec["mode"] == "position":
                r = chain.ik(c[v], position_only=True, seed=seed, **opt)
            else:
                T[:3, :3] = F[k]
                T[:3, 3] = c[v]
                r = chain.ik(T, seed=seed, **opt)
            ok = r.converged and bool(np.all(r.q >= lo) and np.all(r.q <= hi))
            reached[v] += ok
            converged += r.converged
    return reached, np.full(len(c), -1, np.int8), np.zeros(6, np.int64), converged


# ----------------------------------------------------------------------------- the driver

def _directions(directions) -> np.ndarray:
    if np.ndim(directions) == 0:
        return fibonacci_directions(directions)
    dirs = real_array(directions, "directions")
    if dirs.ndim != 2 or dirs.shape[1] != 3 or len(dirs) == 0 or not np.all(np.isfinite(dirs)):
        raise ValueError(f"directions: expected a count or finite unit vectors (D,3), got shape {dirs.shape}")
    nrm = np.linalg.norm(dirs, axis=1)
    if np.any(nrm <= 0):
        raise ValueError("directions: a zero vector has no direction")
    return dirs / nrm[:, None]


def _summary(kind, verdict, codes, converged, nvox, problems):
    """(verdict_counts, ik_counts) of the gathered blocks."""
    if kind == "chain":
        return {"converged": converged, "not_converged": nvox * problems - converged}, {}
    if kind == "pose_arm":
        return _arms.summary(codes)
    vc = {name: int(np.count_nonzero(verdict == k)) for k, name in enumerate(_VERDICTS)}
    ik_counts = {name: int(codes[k]) for k, name in enumerate(_VERDICTS)}
    if kind == "arm5":
        ik_counts["pruned"] = int(codes[5])
    return vc, ik_counts


def capability_map(robot, bounds, voxel, directions=100, *, rolls=1, client=None, progress=True, prune=True,
                   block_voxels=None, workers=None, ik_options=None, seed=0, max_bytes=None) -> CapabilityMap:
    """The capability map of `robot` over the box `bounds` = [(xmin, ymin, zmin), (xmax,
    ymax, zmax)] with cubic voxels of edge `voxel` (the robot's length unit).

    * ``directions``: a count (a Fibonacci lattice, :func:`fibonacci_directions`) or an
      array (D,3) of tool directions (normalized here).  Arm5: the tool line's direction
      l_t; Chain with dof >= 6: the tool z axis, with ``rolls`` poses turned about it;
      PanTilt and Chain with dof < 6: not used (one problem per voxel).
    * ``client``: a ``dask.distributed.Client``; the blocks run on its workers (the robot
      pickled to them), else on a local thread pool of ``workers`` threads (default: all
      cores).  ``progress``: a tqdm bar (IK problems).  ``block_voxels``: voxels per
      block (default: about 2**17 problems per block locally, 2**20 on Dask).
    * ``prune`` (Arm5): skip the IK where the position verdict is unreachable.
    * ``ik_options`` (Chain): keyword arguments of ``Chain.ik`` (default
      max_iterations=50, max_attempts=8); ``seed``: base of the restart seeds.
    * ``max_bytes``: memory allowed for the map (default: half the available memory);
      the need is estimated before anything is allocated.

    ValueError for a voxel <= 0, empty or non-finite bounds, an unknown robot, or a map
    larger than ``max_bytes`` (the message names the size).
    """
    from . import __version__

    kind = _robot_kind(robot)
    origin, v, shape = _grid(bounds, voxel)
    nvox = shape[0] * shape[1] * shape[2]
    workers = _count(workers or os.cpu_count() or 1, "workers", 1)
    need = estimate_bytes(nvox, 1 if client is not None else workers)
    limit = int(max_bytes) if max_bytes is not None else _available_bytes() // 2
    if need > limit:
        count = f"{nvox:,}" if nvox < 10**9 else f"{nvox:.3g}"
        raise ValueError(f"capability map too large: {shape[0]}x{shape[1]}x{shape[2]} = {count} voxels need about "
                         f"{_size(need)} ({_BYTES_PER_VOXEL} B per voxel plus the IK calls in flight), more than "
                         f"max_bytes = {_size(limit)}; use a coarser voxel or smaller bounds")
    dirs = _directions(directions)
    rolls = _count(rolls, "rolls", 1)
    if kind == "arm5":
        mode, method = "tool line", "closed-form"
    elif kind == "pantilt":
        mode, method = "fixation", "closed-form"
    elif kind == "pose_arm":
        mode, method = "pose", "closed-form"
    else:
        mode, method = ("pose" if robot.dof >= 6 else "position"), "numerical"
    if rolls > 1 and mode != "pose":
        raise ValueError(f"rolls = {rolls}: a roll about the tool direction needs pose targets (a Chain with dof >= 6); "
                         f"this robot's targets are a {mode}")
    frames = _frames(dirs, rolls if mode == "pose" else 1)
    problems = 1 if mode in ("position", "fixation") else len(frames)
    opt = dict(max_iterations=50, max_attempts=8)
    opt.update(ik_options or {})
    spec = dict(origin=origin, voxel=v, shape=shape, frames=frames, problems=problems, options=opt, seed=int(seed),
                prune=bool(prune), mode=mode)
    if block_voxels is None:
        target = (1 << 20) if client is not None else (1 << 17)
        if kind == "chain":
            target = 256
        elif kind == "pose_arm":
            target = 1 << 14
        block_voxels = max(1, target // problems)
    block_voxels = int(block_voxels)
    starts = list(range(0, nvox, block_voxels))
    blocks = [(a, min(nvox, a + block_voxels)) for a in starts]
    results = (_run_dask if client is not None else _run_local)(robot, kind, spec, blocks, problems, progress, client,
                                                                workers)
    reached = np.concatenate([r[0] for r in results]).reshape(shape)
    verdict = np.concatenate([r[1] for r in results]).reshape(shape)
    codes = np.sum([r[2] for r in results], axis=0)
    converged = int(sum(int(r[3]) for r in results))
    index = reached / float(problems)
    vc, ik_counts = _summary(kind, verdict, codes, converged, nvox, problems)
    return CapabilityMap(origin, v, shape, dirs, rolls, index, reached, verdict, vc, ik_counts, method, mode,
                         _robot_params(robot, kind), __version__)


def _bar(total, progress):
    try:
        from tqdm.auto import tqdm
    except ImportError:  # pragma: no cover - tqdm is in the extras
        if progress:
            import warnings

            warnings.warn("capability_map: no progress bar without tqdm (pip install tqdm, or progress=False)",
                          stacklevel=3)
        return None
    return tqdm(total=total, unit="IK", unit_scale=True, disable=not progress, desc="capability map")


def _run_local(robot, kind, spec, blocks, problems, progress, client, workers):
    bar = _bar(sum(b - a for a, b in blocks) * problems, progress)
    out = [None] * len(blocks)

    def one(i):
        a, b = blocks[i]
        out[i] = _solve_block(robot, kind, spec, a, b)
        return (b - a) * problems

    try:
        if workers <= 1 or len(blocks) == 1:
            for i in range(len(blocks)):
                n = one(i)
                if bar is not None:
                    bar.update(n)
        else:
            with ThreadPoolExecutor(max_workers=workers) as ex:
                for n in ex.map(one, range(len(blocks))):
                    if bar is not None:
                        bar.update(n)
    finally:
        if bar is not None:
            bar.close()
    return out


def _run_dask(robot, kind, spec, blocks, problems, progress, client, workers):
    try:
        from distributed import as_completed
    except ImportError as exc:
        raise ValueError("client=: the Dask backend needs dask[distributed]: pip install 'cgakin[dask]'") from exc
    robot_f = client.scatter(robot, broadcast=True, hash=False)  # pickled once to every worker; a key of its own
    spec_f = client.scatter(spec, broadcast=True, hash=False)
    futures = [client.submit(_solve_block, robot_f, kind, spec_f, a, b, pure=False) for a, b in blocks]
    bar = _bar(sum(b - a for a, b in blocks) * problems, progress)
    where = {f.key: i for i, f in enumerate(futures)}
    out = [None] * len(blocks)
    try:
        for f in as_completed(futures):
            i = where[f.key]
            out[i] = f.result()
            if bar is not None:
                bar.update((blocks[i][1] - blocks[i][0]) * problems)
    finally:
        if bar is not None:
            bar.close()
    return out
