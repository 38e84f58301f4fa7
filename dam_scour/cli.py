"""Command line: python -m dam_scour run | bench | query | plot (docs/interfaces.md)."""

import argparse
import json
import logging
import math
import os
import resource
import statistics
import sys
import time
import warnings
from pathlib import Path

import numba
import pandas as pd

from dam_scour import __version__, reference_data
from dam_scour.errors import InputError, StabilityError

EXIT_INPUT = 2
EXIT_UNSTABLE = 3
EXIT_OUTPUT = 4  # the output could not be written (disk full, permissions)

log = logging.getLogger("dam_scour")


def _threads(k):
    if k is not None:
        if k < 1 or k > numba.config.NUMBA_NUM_THREADS:
            raise InputError("--threads", f"must be in 1..{numba.config.NUMBA_NUM_THREADS}")
        numba.set_num_threads(k)
    return numba.get_num_threads()


def cmd_run(args):
    from dam_scour.run import execute

    _threads(args.threads)
    execute(args.scene, args.out, args.set or (), args.dp, args.t_end,
            progress=not args.no_progress, snapshots=args.snapshots,
            frame_interval=args.frame_interval, allow_long=args.allow_long)
    return 0


def bench(scene_name, dp=None, steps=200, threads=None, repeats=3, overrides=()):
    """Benchmark the time loop: JIT (first step) excluded, median of `repeats` runs."""
    from dam_scour.run import start

    k = _threads(threads)
    run = start(scene_name, overrides, dp=dp)
    sim, scene = run.sim, run.scene
    t0 = time.perf_counter()
    sim.step()
    first = time.perf_counter() - t0
    t0 = time.perf_counter()
    sim.step()
    typical = time.perf_counter() - t0
    walls = []
    searches = sim.neighbours.builds
    evaluations = sim.force_evaluations
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
        walls.append(time.perf_counter() - t0)
    wall = statistics.median(walls)
    # counted, not assumed: two a Symplectic step, one a leapfrog step (physics.integrator)
    evals_per_step = (sim.force_evaluations - evaluations) / (steps * repeats)
    n = sim.p.n
    return {
        "scene": scene.name, "dp": sim.model.dp, "particles": n, "steps": steps,
        "integrator": scene.get("physics.integrator"),
        "force_evaluations": round(steps * evals_per_step), "threads": k, "wall_s": wall,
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
        from dam_scour.peer import compare, pysph_available

        if not args.tf > 0.0:
            raise InputError("--tf", f"must be a time > 0 s, got {args.tf}")
        if not pysph_available():
            raise InputError("--compare-pysph", "PySPH is not installed "
                                                "(pip install -e '.[bench]')")
        result = compare(dx=args.dp or 0.03, tf=args.tf, threads=_threads(args.threads),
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


# rows a query prints without --all: more is a dump, not an answer (a whole study's bed
# profiles are tens of millions of rows)
MAX_QUERY_ROWS = 100_000


def cmd_query(args):
    from dam_scour.analysis.database import parse_where, query_table, summary

    where = parse_where(args.where)
    with open_dataset(args.results, "RESULTS") as ds:
        if not where and args.var is None and not args.all:
            print(summary(ds))
            return 0
        size = 1
        for dim in (ds[args.var].dims if args.var in ds else ds.dims):
            size *= 1 if _alias_in(dim, where) else ds.sizes[dim]
        if size > MAX_QUERY_ROWS and not args.all:
            raise InputError("--where", f"the selection has {size} rows (more than "
                                        f"{MAX_QUERY_ROWS}): narrow it, or pass --all")
        try:
            table = query_table(ds, where, args.var)
        except InputError as exc:
            if exc.parameter == "--var":
                raise
            raise InputError(f"--where {exc.parameter}", exc.problem) from None
    if args.csv:
        print(table.to_csv(index=False), end="")
    else:
        with pd.option_context("display.max_rows", 200, "display.width", 160):
            print(table.to_string(index=False))
    return 0


def cmd_animate(args):
    from dam_scour.analysis.animation import animate

    out = animate(args.run_dir, args.out, args.fps)
    log.info("wrote %s", out)
    return 0


def _alias_in(dim, where):
    from dam_scour.analysis.database import ALIASES

    return any(ALIASES.get(key) == dim for key in where)


def cmd_plot(args):
    from dam_scour.analysis.plots import plot_run
    from dam_scour.run import check_output_dir

    path = Path(args.run)
    with open_dataset(path, "RUN") as ds:
        if "realization" in ds.dims or "apron_length" in ds.dims:
            raise InputError("RUN", f"{path} is a study dataset; plot takes one run's "
                                    "run.nc (the study's figures: snakemake, results/figures/)")
        if "free_surface_elevation" not in ds or "scene_yaml" not in ds.attrs:
            raise InputError("RUN", f"{path} is not a run's run.nc")
    out = Path(args.out or path.with_name("snapshots.png"))
    check_output_dir(out.parent)
    plot_run(path, args.times, out)
    log.info("wrote %s", out)
    return 0


def open_dataset(path, what):
    """xarray.open_dataset with a one-line error for a missing or unreadable file."""
    import xarray as xr

    path = Path(path)
    if not path.is_file():
        raise InputError(what, f"no such file: {path}")
    try:
        return xr.open_dataset(path)
    except (OSError, ValueError) as exc:
        raise InputError(what, f"{path} is not a readable netCDF file ({exc})") from None


class OneLineParser(argparse.ArgumentParser):
    """Usage errors as one line naming the argument (exit 2), like every input error."""

    def error(self, message):
        self.exit(EXIT_INPUT, f"error: {message} ({self.prog} --help)\n")


def parser():
    ap = OneLineParser(prog="python -m dam_scour", description=__doc__)
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    ap.add_argument("-q", "--quiet", action="store_true", help="warnings and errors only")
    sub = ap.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run one scene and write DIR/run.nc")
    run.add_argument("scene", help="scene YAML file, or the name of one in ./params/scenes/ "
                                   "or among the packaged scenes (e.g. study_case)")
    run.add_argument("--out", required=True, metavar="DIR", help="output folder")
    run.add_argument("--set", action="append", metavar="KEY=VALUE",
                     help="override a scene parameter by its dotted name, SI units "
                          "(e.g. barrier.height=0.05 for 50 mm)")
    run.add_argument("--dp", type=positive_float, metavar="M",
                     help="particle spacing in m (overrides resolution.dp)")
    run.add_argument("--t-end", type=positive_float, metavar="S",
                     help="physical end time in s (overrides time.t_end)")
    run.add_argument("--threads", type=int, metavar="K", help="Numba threads (default: all "
                                                                "cores)")
    run.add_argument("--no-progress", action="store_true",
                     help="no progress bar (it is shown only on a terminal anyway)")
    run.add_argument("--snapshots", action="store_true",
                     help="also write particle snapshots DIR/particles/*.vtu (meshio) and "
                          "their ParaView time series DIR/particles.pvd")
    run.add_argument("--frame-interval", type=positive_float, metavar="S",
                     help="with --snapshots: one snapshot every S s of physical time "
                          "(default: at every output of the scene)")
    run.add_argument("--allow-long", action="store_true",
                     help="run even when the estimated cost exceeds 20 study-case runs "
                          "(the estimate is printed before every run)")
    run.set_defaults(func=cmd_run)
    b = sub.add_parser("bench", help="time the solver on a scene (JIT excluded, median of "
                                     "repeats)")
    b.add_argument("--scene", default="dam_break_study_rigid", help="scene file or name")
    b.add_argument("--dp", type=positive_float, metavar="M", help="particle spacing in m "
                   "(with --compare-pysph: PySPH's dx, default 0.03)")
    b.add_argument("--steps", type=int, default=200, help="time steps per repeat")
    b.add_argument("--threads", type=int, metavar="K", help="Numba threads (default: all)")
    b.add_argument("--repeats", type=int, default=3, help="repeats; the median is reported")
    b.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scene parameter by its dotted name")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.add_argument("--compare-pysph", action="store_true",
                   help="PySPH 1.0b2's dam_break_2d against our dam_break_ko, same dx")
    b.add_argument("--ko-data", default=str(reference_data("koshizuka_oka_1996_front.csv")),
                   help="Koshizuka & Oka front data for --compare-pysph (default: the "
                        "copy shipped with the package)")
    b.add_argument("--tf", type=float, default=0.7, metavar="S",
                   help="physical end time of --compare-pysph in s (default 0.7; PySPH "
                        "1.0b2 crashes at dx = 0.01 after ~0.05 s)")
    b.set_defaults(func=cmd_bench)
    q = sub.add_parser("query", help="print a selection of a study or run dataset")
    q.add_argument("results", metavar="RESULTS.nc")
    q.add_argument("--where", default="",
                   help="coordinates in SI units, e.g. L=0.5,H=0.025,time=1.8 (m, m, s)")
    q.add_argument("--var", help="one variable (default: all)")
    q.add_argument("--csv", action="store_true", help="CSV instead of a text table")
    q.add_argument("--all", action="store_true",
                   help="print the whole selection however large (without a selection: "
                        "every value of the dataset)")
    q.set_defaults(func=cmd_query)
    pl = sub.add_parser("plot", help="free surface and bed of a run at some instants")
    pl.add_argument("run", metavar="RUN.nc", help="a run's run.nc (not study.nc)")
    pl.add_argument("--times", type=float, nargs="+", default=[0.25, 0.5, 0.75],
                    metavar="S", help="instants in s")
    pl.add_argument("--out", help="PNG file (default: snapshots.png beside RUN.nc)")
    pl.set_defaults(func=cmd_plot)
    an = sub.add_parser("animate", help="a GIF or MP4 of a run's particles beside S(t)")
    an.add_argument("run_dir", metavar="RUN_DIR",
                    help="a run's folder, written with --snapshots (and --frame-interval)")
    an.add_argument("--out", help="GIF or MP4 file (default: RUN_DIR/animation.gif)")
    an.add_argument("--fps", type=positive_float, default=10.0, help="frames per second")
    an.set_defaults(func=cmd_animate)
    return ap


def one_line_warning(message, category, filename, lineno, line=None):
    """A warning as one line, without the source line Python prints under it."""
    return f"{category.__name__}: {message}"


def positive_float(text):
    """argparse type: a positive finite number (a one-line usage error otherwise)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text}")
    return value


_interrupts = []  # see interrupted()


def command(argv=None):
    """The console command (dam-scour, python -m dam_scour): main(), and after an
    interrupt an exit without the interpreter's teardown (see interrupted)."""
    from dam_scour.run import EXIT_INTERRUPTED, leave_now

    code = main(argv)
    if code == EXIT_INTERRUPTED:
        leave_now(code)
    return code


def main(argv=None):
    args = parser().parse_args(argv)
    from dam_scour.run import install_stop_handlers, stop_requested

    install_stop_handlers()  # Ctrl-C and SIGTERM, even during a compilation
    logging.basicConfig(level=logging.WARNING if args.quiet else logging.INFO,
                        format="%(levelname)s: %(message)s" if args.quiet else "%(message)s")
    logging.captureWarnings(True)  # the solver's warnings through logging, not the bar
    warnings.formatwarning = one_line_warning
    try:
        return args.func(args)
    except BrokenPipeError:
        # the reader went away (| head): a normal end; stdout goes nowhere from here so
        # that the interpreter's own flush at exit does not fail again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except InputError as exc:
        log.error("error: %s", exc)
        return EXIT_INPUT
    except StabilityError as exc:
        log.error("unstable: %s", exc)
        return EXIT_UNSTABLE
    except OSError as exc:
        log.error("cannot write the output: %s", exc)
        return EXIT_OUTPUT
    except KeyboardInterrupt as exc:
        return interrupted(exc)
    except Exception as exc:
        # an interrupt that landed inside a compilation's callback surfaces as that
        # compilation's failure: it is still the interrupt
        if not stop_requested():
            raise
        return interrupted(exc)


def interrupted(exc):
    """The one line of an interrupted command. The exception is kept: freeing its frames
    would dispose of a half-built compiler module, which can crash; the command then
    leaves without the interpreter's teardown (__main__)."""
    from dam_scour.run import EXIT_INTERRUPTED, interrupt_handled

    interrupt_handled()
    _interrupts.append(exc)
    log.error("interrupted: nothing was written")
    return EXIT_INTERRUPTED
