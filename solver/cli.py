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
import pandas as pd
import yaml

from . import reference_data
from .errors import InputError, StabilityError

EXIT_INPUT = 2
EXIT_UNSTABLE = 3


def _threads(k):
    if k is not None:
        if k < 1 or k > numba.config.NUMBA_NUM_THREADS:
            raise InputError("--threads", f"must be in 1..{numba.config.NUMBA_NUM_THREADS}")
        numba.set_num_threads(k)
    return numba.get_num_threads()


def execute_run(scene_name, out, overrides=(), dp=None, t_end=None, progress=True,
                snapshots=False):
    """Run one scene and write out/run.nc (atomically) and out/scene.resolved.yaml.

    Everything is validated before `out` is created, so bad input leaves nothing."""
    from .diagnostics import Recorder
    from .output import build_dataset, write_atomic
    from .scene import load_scene
    from .simulation import Simulation

    scene = load_scene(scene_name, overrides, dp=dp, t_end=t_end)
    sim = Simulation(scene)  # geometry errors surface here, before `out` exists
    recorder = Recorder(sim)
    out = Path(out)
    hook = recorder.sample
    if snapshots:
        from .snapshots import SnapshotWriter

        writer = SnapshotWriter(out / "particles")

        def hook(s):
            recorder.sample(s)
            writer.write(s)

    sim.run(scene.values["time"]["t_end"], scene.values["time"]["output_interval"],
            on_output=hook, progress=progress)
    out.mkdir(parents=True, exist_ok=True)
    write_atomic(build_dataset(sim, recorder), out / "run.nc")
    (out / "scene.resolved.yaml").write_text(
        yaml.safe_dump({"scene": scene.name, "parameters": scene.flat}, sort_keys=True))
    print(f"wrote {out / 'run.nc'}: {sim.steps} steps, {sim.p.n} particles, "
          f"{sim.wall_time_s:.1f} s wall", file=sys.stderr)
    return sim


def cmd_run(args):
    _threads(args.threads)
    execute_run(args.scene, args.out, args.set or (), args.dp, args.t_end,
                progress=not args.no_progress, snapshots=args.snapshots)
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
    searches = sim.neighbours.builds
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
        # the cell searches of the kept neighbour list: one every this many steps
        "steps_per_neighbour_search":
            steps * repeats / max(sim.neighbours.builds - searches, 1),
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "machine": f"{os.cpu_count()} cpus, {sys.platform}",
    }


def cmd_bench(args):
    if args.compare_pysph:
        from .peer import compare, pysph_available

        if not pysph_available():
            raise InputError("--compare-pysph", "PySPH is not installed "
                                                "(pip install -e '.[bench]')")
        result = compare(dx=args.dp or 0.03, tf=0.7, threads=_threads(args.threads),
                         data_path=args.ko_data)
        print(json.dumps(result) if args.json else json.dumps(result, indent=1))
        return 0
    result = bench(args.scene, args.dp, args.steps, args.threads, args.repeats, args.set or ())
    if args.json:
        print(json.dumps(result))
    else:
        for k, v in result.items():
            print(f"{k:>22}: {v}")
    return 0


def cmd_query(args):
    from .database import open_study, parse_where, query_table

    path = Path(args.results)
    if not path.exists():
        raise InputError("RESULTS", f"no such file: {path}")
    try:
        where = parse_where(args.where)
        with open_study(path) as ds:
            table = query_table(ds, where, args.var)
    except (KeyError, ValueError) as exc:
        raise InputError("--where" if "selector" in str(exc) or "key=value" in str(exc)
                         else "--var", str(exc).strip("'\"")) from None
    if args.csv:
        print(table.to_csv(index=False), end="")
    else:
        with pd.option_context("display.max_rows", 200, "display.width", 160):
            print(table.to_string(index=False))
    return 0


def cmd_plot(args):
    from .plots import plot_run

    path = Path(args.run)
    if not path.exists():
        raise InputError("RUN", f"no such file: {path}")
    out = Path(args.out or path.with_name("snapshots.png"))
    plot_run(path, args.times, out)
    print(f"wrote {out}", file=sys.stderr)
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
    run.add_argument("--snapshots", action="store_true",
                     help="also write particle snapshots DIR/particles/*.vtu (meshio)")
    run.set_defaults(func=cmd_run)
    b = sub.add_parser("bench", help="time the solver on a scene")
    b.add_argument("--scene", default="dam_break_study_rigid")
    b.add_argument("--dp", type=float)
    b.add_argument("--steps", type=int, default=200)
    b.add_argument("--threads", type=int)
    b.add_argument("--repeats", type=int, default=3)
    b.add_argument("--set", action="append", metavar="KEY=VALUE")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.add_argument("--compare-pysph", action="store_true",
                   help="PySPH 1.0b2's dam_break_2d against our dam_break_ko, same dx")
    b.add_argument("--ko-data", default=str(reference_data("koshizuka_oka_1996_front.csv")),
                   help="Koshizuka & Oka front data for --compare-pysph (default: the "
                        "copy shipped with the package)")
    b.set_defaults(func=cmd_bench)
    q = sub.add_parser("query", help="print a selection of a study or run dataset")
    q.add_argument("results", metavar="RESULTS.nc")
    q.add_argument("--where", default="", help="e.g. L=0.5,H=0.025,time=1.8")
    q.add_argument("--var", help="one variable")
    q.add_argument("--csv", action="store_true", help="CSV instead of a text table")
    q.set_defaults(func=cmd_query)
    pl = sub.add_parser("plot", help="free surface and bed of a run at some instants")
    pl.add_argument("run", metavar="RUN.nc")
    pl.add_argument("--times", type=float, nargs="+", default=[0.25, 0.5, 0.75])
    pl.add_argument("--out", help="PNG file (default: snapshots.png beside RUN.nc)")
    pl.set_defaults(func=cmd_plot)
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
