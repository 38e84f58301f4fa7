"""Command line: python -m solver run | bench (INTERFACES.md)."""

import argparse
import json
import os
import resource
import statistics
import sys
import time
from pathlib import Path

import numba
import yaml

from .errors import InputError, StabilityError

EXIT_INPUT = 2
EXIT_UNSTABLE = 3


def _threads(k):
    if k is not None:
        if k < 1 or k > numba.config.NUMBA_NUM_THREADS:
            raise InputError("--threads", f"must be in 1..{numba.config.NUMBA_NUM_THREADS}")
        numba.set_num_threads(k)
    return numba.get_num_threads()


def cmd_run(args):
    from .diagnostics import Recorder
    from .output import build_dataset, write_atomic
    from .scene import load_scene
    from .simulation import Simulation

    scene = load_scene(args.scene, args.set or (), dp=args.dp, t_end=args.t_end)
    _threads(args.threads)
    sim = Simulation(scene)  # geometry errors surface here, before DIR exists
    recorder = Recorder(sim)
    sim.run(scene.values["time"]["t_end"], scene.values["time"]["output_interval"],
            on_output=recorder.sample, progress=not args.no_progress)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ds = build_dataset(sim, recorder)
    write_atomic(ds, out / "run.nc")
    (out / "scene.resolved.yaml").write_text(
        yaml.safe_dump({"scene": scene.name, "parameters": scene.flat}, sort_keys=True))
    print(f"wrote {out / 'run.nc'}: {sim.steps} steps, {sim.p.n} particles, "
          f"{sim.wall_time_s:.1f} s wall", file=sys.stderr)
    return 0


def bench(scene_name, dp=None, steps=200, threads=None, repeats=3, overrides=()):
    """Benchmark the time loop: JIT (first step) excluded, median of `repeats` runs."""
    from .scene import load_scene
    from .simulation import Simulation

    k = _threads(threads)
    scene = load_scene(scene_name, overrides, dp=dp)
    sim = Simulation(scene)
    t0 = time.perf_counter()
    sim.step()
    first = time.perf_counter() - t0
    t0 = time.perf_counter()
    sim.step()
    typical = time.perf_counter() - t0
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
        walls.append(time.perf_counter() - t0)
    wall = statistics.median(walls)
    evals_per_step = 2
    n = sim.p.n
    return {
        "scene": scene.name, "dp": sim.model.dp, "particles": n, "steps": steps,
        "force_evaluations": steps * evals_per_step, "threads": k, "wall_s": wall,
        "repeats": repeats, "wall_s_all": walls,
        "particle_steps_per_s": n * steps / wall,
        "particle_evals_per_s": n * steps * evals_per_step / wall,
        "jit_s": max(first - typical, 0.0),
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "machine": f"{os.cpu_count()} cpus, {sys.platform}",
    }


def cmd_bench(args):
    result = bench(args.scene, args.dp, args.steps, args.threads, args.repeats, args.set or ())
    if args.json:
        print(json.dumps(result))
    else:
        for k, v in result.items():
            print(f"{k:>22}: {v}")
    return 0


def parser():
    ap = argparse.ArgumentParser(prog="python -m solver", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run one scene and write DIR/run.nc")
    run.add_argument("scene", help="scene YAML file or a name under params/scenes/")
    run.add_argument("--out", required=True, help="output folder")
    run.add_argument("--set", action="append", metavar="KEY=VALUE",
                     help="override a scene parameter by its dotted name")
    run.add_argument("--dp", type=float, help="particle spacing (overrides resolution.dp)")
    run.add_argument("--t-end", type=float, help="physical end time (overrides time.t_end)")
    run.add_argument("--threads", type=int, help="Numba threads (default: all cores)")
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    run.set_defaults(func=cmd_run)
    b = sub.add_parser("bench", help="time the solver on a scene")
    b.add_argument("--scene", default="dam_break_study_rigid")
    b.add_argument("--dp", type=float)
    b.add_argument("--steps", type=int, default=200)
    b.add_argument("--threads", type=int)
    b.add_argument("--repeats", type=int, default=3)
    b.add_argument("--set", action="append", metavar="KEY=VALUE")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.set_defaults(func=cmd_bench)
    return ap


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except StabilityError as exc:
        print(f"unstable: {exc}", file=sys.stderr)
        return EXIT_UNSTABLE
