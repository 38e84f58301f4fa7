"""One run: scene -> Simulation -> Recorder -> run.nc (and snapshots).

The one place where a scene is loaded, simulated, recorded and written: the command line,
the workflow's scripts, the benchmark, the peer comparison and the tests all go through
`start` and `Run.advance`, and `execute` adds the files. Everything that can be checked
before the computation is checked first, so bad input costs nothing and leaves nothing;
a run that fails or is interrupted leaves no file that looks complete.
"""

import logging
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
from dataclasses import dataclass
from pathlib import Path

from tqdm.contrib.logging import logging_redirect_tqdm

from dam_scour.cost import check as check_cost
from dam_scour.cost import estimate
from dam_scour.diagnostics import Recorder
from dam_scour.engine.precompile import ensure_cached, reassociating_kernels
from dam_scour.engine.simulation import Simulation
from dam_scour.errors import InputError
from dam_scour.output import build_dataset, runnable_scene_yaml, write_atomic
from dam_scour.scene import Scene, load_scene

log = logging.getLogger(__name__)

RESULT_FILES = ("run.nc", "scene.resolved.yaml", "particles", "particles.pvd")
ORPHAN_GRACE_S = 30  # s a job whose workflow is gone may take to stop cleanly
STOP_GRACE_S = 3.0  # s the main thread has to act on an interrupt before the process leaves
EXIT_INTERRUPTED = 130  # as a shell reports SIGINT
# set by an interrupt (Ctrl-C, SIGTERM, which the orphan guard sends); the time loop checks it at
# every step, so an interrupt that a compilation in progress swallowed still stops the run
_stop_requested = threading.Event()
_orphan_guard = None  # the job's guard process (configure_job)
_interrupt_handled = threading.Event()  # the main thread has taken the interrupt
_cleanups = []  # what removes the partial output of the run in progress (execute)


def request_stop(signum=None, frame=None):
    """Signal handler: stop the run, now (KeyboardInterrupt) and, should that be
    swallowed, at the next time step."""
    _stop_requested.set()
    raise KeyboardInterrupt(f"signal {signum}" if signum is not None else "stop requested")


def install_stop_handlers():
    """Ctrl-C and SIGTERM stop a run, cleaning up after it, within a few seconds even
    while the main thread is inside a compilation: Python runs a signal handler only
    between bytecodes, but the signal's C handler writes to the wakeup fd at once, and a
    thread reading it (the compiler releases the interpreter lock) removes the partial
    output and leaves if the main thread has not taken the interrupt within
    STOP_GRACE_S."""
    signal.signal(signal.SIGINT, request_stop)
    signal.signal(signal.SIGTERM, request_stop)
    quiet_interrupts()
    reader, writer = socket.socketpair()
    writer.setblocking(False)
    signal.set_wakeup_fd(writer.fileno(), warn_on_full_buffer=False)
    threading.Thread(target=_leave_if_stuck, args=(reader, writer), daemon=True).start()


def _leave_if_stuck(reader, writer):  # writer: kept open as long as this thread lives
    while reader.recv(1)[0] not in (signal.SIGINT, signal.SIGTERM):
        pass
    _stop_requested.set()
    if _interrupt_handled.wait(STOP_GRACE_S):
        return
    for cleanup in reversed(_cleanups):
        cleanup()
    log.error("interrupted: nothing was written")
    leave_now(EXIT_INTERRUPTED)


def leave_now(code):
    """End the process at once, its output flushed, skipping the interpreter's teardown
    (which would dispose of a compilation an interrupt cut short, and can crash)."""
    logging.shutdown()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)


def interrupt_handled():
    """The main thread took the interrupt and cleans up: the stop thread stands down."""
    _interrupt_handled.set()


def quiet_interrupts():
    """An interrupt raised where Python cannot propagate it (a compiler's callback) is
    reported by the interpreter as an 'Exception ignored' traceback: the run stops at its
    next step anyway (stop_requested), so say nothing of it."""
    default = sys.unraisablehook

    def hook(unraisable):
        if not (isinstance(unraisable.exc_value, KeyboardInterrupt) and stop_requested()):
            default(unraisable)

    sys.unraisablehook = hook


def stop_requested() -> bool:
    return _stop_requested.is_set()


@dataclass
class Run:
    scene: Scene
    sim: Simulation
    recorder: Recorder

    @property
    def t_end(self) -> float:
        return self.scene.values["time"]["t_end"]

    @property
    def output_interval(self) -> float:
        return self.scene.values["time"]["output_interval"]

    def advance(self, every=None, on_output=None, progress=False, frame_interval=None,
                on_frame=None):
        """Simulate to t_end, recording every output instant (every `every` s if given,
        else the scene's output interval) and calling on_output(sim) after each.

        progress: a tqdm bar on stderr when it is a terminal (never into a log file);
        warnings are routed through logging so that they do not break the bar."""

        def hook(sim):
            self.recorder.sample(sim)
            if on_output is not None:
                on_output(sim)

        interval = self.output_interval if every is None else every
        with logging_redirect_tqdm():
            self.sim.run(self.t_end, interval, on_output=hook, progress=progress,
                         stop=stop_requested, frame_interval=frame_interval,
                         on_frame=on_frame)
        return self


def start(scene_name, overrides=(), dp=None, t_end=None, precompile=True) -> Run:
    """Load and validate a scene and build its particles (raises InputError); its
    kernels come from Numba's cache, compiled there first where they are not
    (engine/precompile.py), so that a run's results do not depend on the cache."""
    scene = load_scene(scene_name, overrides, dp=dp, t_end=t_end)
    sim = Simulation(scene)
    if precompile:
        ensure_cached(runnable_scene_yaml(scene), reassociating_kernels(sim.model))
    for warning in sim.geometry.warnings:  # lattice rounding, overlapping blocks
        log.warning("%s", warning)
    return Run(scene, sim, Recorder(sim))


def check_output_dir(out) -> Path:
    """`out` must be a folder, or a path whose nearest existing parent is a writable
    folder: checked before any computation (InputError naming --out)."""
    if not str(out).strip():
        raise InputError("--out", "must name a folder (an empty name would write into the "
                                  "current one)")
    out = Path(out)
    longest = max((len(part.encode()) for part in out.parts), default=0)
    name_max = os.pathconf("/", "PC_NAME_MAX") if hasattr(os, "pathconf") else 255
    if longest > name_max:
        raise InputError("--out", f"a name in it is {longest} bytes long (at most "
                                  f"{name_max})")
    if out.exists() and not out.is_dir():
        raise InputError("--out", f"{out} exists and is not a folder")
    parent = out
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError("--out", f"{parent} is not a folder")
    try:  # os.access says yes to root everywhere: try it (and /proc refuses even root)
        with tempfile.TemporaryFile(dir=parent):
            pass
    except OSError as exc:
        raise InputError("--out", f"{parent} is not writable ({exc.strerror})") from None
    return out


# bytes a run.nc needs at most per output instant and bed-grid point (three profiles of
# float64, uncompressed) and per instant for its ~60 series; a snapshot per particle
# (eight fields as VTK XML text)
BYTES_PER_PROFILE_POINT = 3 * 8
BYTES_PER_INSTANT = 60 * 8
BYTES_PER_SNAPSHOT_PARTICLE = 200


def check_free_space(out, run, snapshots=False, frame_interval=None):
    """Refuse, before computing, a run whose output cannot fit on the disk of `out`."""
    values = run.scene.values
    t_end, every = values["time"]["t_end"], values["time"]["output_interval"]
    instants = t_end / every + 2
    nx = run.recorder.x.size
    need = instants * (nx * BYTES_PER_PROFILE_POINT + BYTES_PER_INSTANT)
    if snapshots:
        frames = t_end / (frame_interval or every) + 2
        need += frames * run.sim.p.n * BYTES_PER_SNAPSHOT_PARTICLE
    parent = out
    while not parent.exists():
        parent = parent.parent
    free = shutil.disk_usage(parent).free
    if free < need:
        raise InputError("--out", f"the run needs about {need / 1e6:.1f} MB and {parent} "
                                  f"has {free / 1e6:.1f} MB free")


def clear_results(out: Path):
    """Remove a former run's results from `out` (the new run replaces them whether it
    succeeds or not, so that nothing left there belongs to another run)."""
    for name in RESULT_FILES:
        path = out / name
        if path.is_dir():
            shutil.rmtree(path)
        elif path.exists():
            path.unlink()


def execute(scene_name, out, overrides=(), dp=None, t_end=None, progress=False,
            snapshots=False, frame_interval=None, allow_long=False) -> Run:
    """Run one scene and write out/run.nc and out/scene.resolved.yaml (and, with
    snapshots, out/particles/*.vtu with their ParaView time series out/particles.pvd:
    at every output, or every frame_interval s where given). Its cost is estimated and
    logged before it computes; a run past cost.LONG_RUN_FACTOR study-case runs is
    refused unless allow_long."""
    if frame_interval is not None and not (math.isfinite(frame_interval)
                                           and frame_interval > 0):
        raise InputError("--frame-interval", f"must be a time > 0 s, got {frame_interval:g}")
    if frame_interval is not None and not snapshots:
        raise InputError("--frame-interval", "takes effect with --snapshots")
    out = check_output_dir(out)
    run = start(scene_name, overrides, dp, t_end)  # input errors surface here
    import numba

    run.sim.prime()  # the state at t = 0, whose stable step gives the cost
    cost = estimate(run.sim, run.t_end)
    log.info("%s", cost.text(numba.get_num_threads()))
    check_cost(cost, allow_long, threads=numba.get_num_threads())
    check_free_space(out, run, snapshots, frame_interval)
    created = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    clear_results(out)
    staging = Path(tempfile.mkdtemp(prefix=".particles.", suffix=".partial", dir=out))

    def remove_partial_output():
        clear_results(out)
        shutil.rmtree(staging, ignore_errors=True)
        if created and out.is_dir() and not any(out.iterdir()):  # a failed run leaves no trace
            out.rmdir()

    _cleanups.append(remove_partial_output)
    try:
        writer = None
        if snapshots:
            from dam_scour.snapshots import SnapshotWriter

            writer = SnapshotWriter(staging)
        if frame_interval is None:
            run.advance(on_output=writer.write if writer else None, progress=progress)
        else:
            run.advance(progress=progress, frame_interval=frame_interval,
                        on_frame=writer.write)
        ds = build_dataset(run.sim, run.recorder)
        if writer is not None:
            writer.finish(out / "particles.pvd", out / "particles")
        (out / "scene.resolved.yaml").write_text(runnable_scene_yaml(run.scene))
        write_atomic(ds, out / "run.nc")  # last: its presence means the run completed
    except BaseException:
        if stop_requested():
            interrupt_handled()
        remove_partial_output()
        raise
    finally:
        _cleanups.remove(remove_partial_output)
        shutil.rmtree(staging, ignore_errors=True)
    sim = run.sim
    log.info("wrote %s: %d steps, %d particles, %.1f s wall", out / "run.nc", sim.steps,
             sim.p.n, sim.wall_time_s)
    return run


def configure_job(log_path, threads=None, orphan_grace_s=ORPHAN_GRACE_S):
    """A workflow job: log records (warnings included) go to the rule's log file, and
    the rule's threads to Numba (Snakemake sets no NUMBA_NUM_THREADS). A job stops as
    if interrupted (cleaning up after itself) on SIGTERM, and so when the Snakemake
    process that started it is gone (killed): a separate guard process
    (dam_scour.orphan_guard) sends the SIGTERM and, past orphan_grace_s, a SIGKILL, so
    that no job writes on into results/ as an orphan, whatever it is computing."""
    import numba

    logging.basicConfig(filename=log_path, filemode="w", level=logging.INFO,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s", force=True)
    logging.captureWarnings(True)
    if threads is not None:
        numba.set_num_threads(threads)
    install_stop_handlers()
    global _orphan_guard
    _orphan_guard = subprocess.Popen(
        [sys.executable, "-m", "dam_scour.orphan_guard", str(os.getpid()), str(os.getppid()),
         str(orphan_grace_s), str(log_path)],
        stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def check(scene_name, overrides=(), dp=None, t_end=None) -> str:
    """Validate a run without computing it (scene, geometry, memory); returns the
    config_sha256 its run.nc will carry (raises InputError)."""
    from dam_scour.scene.geometry import build

    scene = load_scene(scene_name, overrides, dp=dp, t_end=t_end)
    build(scene.values)
    return scene.sha256
