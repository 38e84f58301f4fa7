"""Careless and hostile input: every case below ends within seconds, with exit 2 and one
line `error: <parameter>: ...` that names the parameter, and leaves nothing behind. The
expressions that used to hang (Python's integer powers) are run in a subprocess with a
timeout, so that a regression fails instead of hanging the suite."""

import os
import signal
import subprocess
import sys
import time

import pytest
from conftest import ROOT

from dam_scour.errors import InputError
from dam_scour.scene import load_scene

# what ran for ever, or printed a traceback, before the evaluator was bounded
EXPRESSIONS = ["10**10**10", "9**9**8", "2**2**40", "1/0", "sqrt(-1)", "10.0**400",
               "1e308**2", "min()", "1" + "0" * 400, "1" + "0" * 5000,
               "(" * 5000 + "1" + ")" * 5000, "+".join(["1"] * 100_000),
               "*".join(["2"] * 2000), "-" * 100_000 + "1", ".nan", ".inf", "1e300*10",
               "sqrt(1, 2)", "apron.length"]


def run_cli(*args, cwd=None, timeout=30):
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-m", "dam_scour", *args], capture_output=True,
                       text=True, timeout=timeout, cwd=cwd)
    return r, time.monotonic() - t0


@pytest.mark.parametrize("expr", EXPRESSIONS, ids=lambda e: e[:24])
def test_a_hostile_expression_is_one_line_naming_the_parameter(expr):
    t0 = time.monotonic()
    with pytest.raises(InputError) as info:
        load_scene("study_case", [f"apron.length={expr}"])
    assert info.value.parameter == "apron.length", str(info.value)
    assert "\n" not in str(info.value) and len(str(info.value)) < 300
    assert time.monotonic() - t0 < 2.0  # no computation of a huge integer


@pytest.mark.parametrize("expr", ["10**10**10", "9**9**8", "2**2**40"])
def test_the_former_hangs_end_in_seconds_on_the_command_line(tmp_path, expr):
    out = tmp_path / "o"
    r, elapsed = run_cli("run", "study_case", "--out", str(out), "--set",
                         f"apron.length={expr}", timeout=60)
    assert r.returncode == 2 and r.stderr.startswith("error: apron.length:"), r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and elapsed < 30
    assert not out.exists()


def _scene_file(tmp_path, name, content):
    path = tmp_path / name
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    return path


def _alias_bomb():
    levels = ["a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    for prev, cur in zip("abcdefgh", "bcdefghi", strict=True):
        levels.append(f"{cur}: &{cur} [" + ", ".join([f"*{prev}"] * 9) + "]")
    return "name: bomb\nparameters:\n" + "".join(f"  {line}\n" for line in levels)


STUDY = (ROOT / "dam_scour" / "data" / "scenes" / "study_case.yaml").read_text()
SCENE_FILES = [
    ("alias bomb", _alias_bomb(), "SCENE", "aliases"),
    ("random bytes", bytes(range(256)) * 40, "SCENE", "not UTF-8"),
    ("latin-1", STUDY.replace("One case", "Un cas d\xe9fini").encode("latin-1"), "SCENE",
     "not UTF-8"),
    ("misspelt key", STUDY.replace("tank: {length: 3.0", "tank: {lenght: 3.0"),
     "tank.lenght", "did you mean 'length'"),
    ("huge literal", STUDY.replace("tank: {length: 3.0", "tank: {length: 1" + "0" * 400),
     "tank.length", "out of range"),
    ("5000 digits", STUDY.replace("tank: {length: 3.0", "tank: {length: 1" + "0" * 5000),
     "SCENE", "cannot be read"),
    ("supersonic current", STUDY.replace("column: {phase: water,",
                                         "column: {phase: water, velocity_x: 1.0e3,"),
     "fluid.column.velocity_x", "must be <= 100"),
]


@pytest.mark.parametrize("label, content, parameter, message", SCENE_FILES,
                         ids=[s[0] for s in SCENE_FILES])
def test_a_hostile_scene_file_is_one_line(tmp_path, label, content, parameter, message):
    path = _scene_file(tmp_path, "scene.yaml", content)
    out = tmp_path / "o"
    r, elapsed = run_cli("run", str(path), "--out", str(out))
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith(f"error: {parameter}:") and message in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and elapsed < 20
    assert not out.exists()


OPTIONS = [
    (["--set", "sediment.density=999"], "sediment.density", "not denser than the water"),
    (["--set", "sediment.friction_angle_deg=0"], "sediment.friction_angle_deg",
     "not a granular material"),
    (["--set", "tank.lenght=3"], "tank.lenght", "did you mean 'tank.length'"),
    (["--set", "apron.length=.nan"], "apron.length", "finite"),
    (["--t-end", "1e300"], "time.t_end", "must be <="),
    (["--set", "apron.length=" + "9" * 2000], "apron.length", "characters"),
]


@pytest.mark.parametrize("args, parameter, message", OPTIONS, ids=[o[1] for o in OPTIONS])
def test_a_bad_option_names_its_own_parameter(tmp_path, args, parameter, message):
    out = tmp_path / "o"
    r, elapsed = run_cli("run", "study_case", "--out", str(out), *args)
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith(f"error: {parameter}:") and message in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and elapsed < 20
    assert not out.exists()


@pytest.mark.parametrize("out, message", [("", "must name a folder"),
                                          ("x" * 300, "bytes long")])
def test_an_impossible_output_folder_is_exit_2(tmp_path, out, message):
    r, _ = run_cli("run", "still_water", "--out", out, cwd=tmp_path)
    assert r.returncode == 2 and r.stderr.startswith("error: --out:"), r.stderr
    assert message in r.stderr and list(tmp_path.iterdir()) == []


JOB = """
import signal, sys, time
from dam_scour.run import configure_job
configure_job(sys.argv[1], orphan_grace_s=2)
if sys.argv[2] == "refuses":
    signal.signal(signal.SIGTERM, signal.SIG_IGN)  # as a job stuck where it cannot stop
print("ready", flush=True)
if sys.argv[2] == "holds the lock":
    x = 10 ** 10 ** 9  # minutes of C code that never releases the interpreter lock
else:
    time.sleep(600)
"""

WORKFLOW_STAND_IN = """
import subprocess, sys, time
job = subprocess.Popen([sys.executable, "-c", *sys.argv[1:]], stdout=subprocess.PIPE,
                       stderr=subprocess.DEVNULL, text=True)
assert job.stdout.readline().strip() == "ready"
print(job.pid, flush=True)
time.sleep(600)
"""


def running(pid):
    """A live process (a zombie waiting for its reaper counts as ended)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("behaviour, ending", [
    ("holds the lock", "is gone: stopping job"),  # a watchdog thread would never run
    ("refuses", "did not stop within 2 s: killed"),
])
def test_a_job_does_not_outlive_its_killed_workflow(tmp_path, behaviour, ending):
    """The workflow killed with SIGKILL while its job computes in C without releasing
    the interpreter lock (where a watchdog thread inside the job never runs), or while
    the job ignores SIGTERM: the guard process stops the job, by SIGTERM or past its
    grace (2 s here) by SIGKILL, and says which in the job's log."""
    log = tmp_path / "job.log"
    workflow = subprocess.Popen([sys.executable, "-c", WORKFLOW_STAND_IN, JOB, str(log),
                                 behaviour], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    job = int(workflow.stdout.readline())
    time.sleep(1.0)
    assert running(job)  # it computes: only the guard can stop it
    os.kill(workflow.pid, signal.SIGKILL)
    workflow.wait()
    t_kill = time.monotonic()
    # 2 s grace + 0.5 s polling twice + process start: 10 s leaves room on a busy machine
    while running(job):
        assert time.monotonic() < t_kill + 10, "the job outlived its workflow"
        time.sleep(0.2)
    text = log.read_text()
    assert "is gone: stopping job" in text and ending in text, text
    assert ("killed" in text) == (behaviour == "refuses"), text


OVERLAPPING = """
name: overlapping
tank: {length: 1.0, height: 0.5}
solids:
  floor_step: {x: [0.0, 0.4], z: [0.0, 0.1]}
fluid:
  bed: {phase: sediment, x: [0.5, 1.0], z: [0.0, 0.1]}
  water: {phase: water, x: [0.0, 0.7], z: [0.0, 0.3]}
resolution: {dp: 0.02}
time: {t_end: 0.01, output_interval: 0.005}
"""


def test_overlapping_blocks_are_a_warning_naming_both(tmp_path):
    """A water block laid over a floor solid and over part of a bed: the run says so,
    naming each pair, and how the overlap was settled; the numbers of shared sites are
    the lattice's (0.4 x 0.1 m and 0.2 x 0.1 m at dp 0.02 m: 100 and 50)."""
    from dam_scour.scene.geometry import build

    scene = load_scene(str(_scene_file(tmp_path, "overlapping.yaml", OVERLAPPING)))
    warnings = [w for w in build(scene.values).warnings if "overlaps" in w]
    assert warnings == [
        "fluid.water: overlaps solids.floor_step at 100 lattice sites; the solid keeps them",
        "fluid.water: overlaps fluid.bed at 50 lattice sites; fluid.water replaces it there"]
    r, _ = run_cli("run", str(tmp_path / "overlapping.yaml"), "--out", str(tmp_path / "o"),
                   timeout=300)
    assert r.returncode == 0, r.stderr
    assert "overlaps solids.floor_step" in r.stderr and "overlaps fluid.bed" in r.stderr


def test_a_block_inside_another_is_meant_and_not_warned():
    """A grain in water (the settling_grain scene): an inclusion, no overlap warning."""
    from dam_scour.scene.geometry import build

    warnings = build(load_scene("settling_grain").values).warnings
    assert not [w for w in warnings if "overlaps" in w], warnings


def test_sigterm_during_a_cold_compilation_ends_in_seconds_in_one_line(tmp_path):
    """SIGTERM while the kernels compile into an empty cache (where an interrupt can land
    inside the compiler's callbacks): exit 130 within seconds, one line, nothing written;
    three interrupts at different stages of the compilation, into one cache, then the
    same command completes from what that cache holds (a save cut short spoils nothing)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    out = tmp_path / "o"
    # a cold settled_bed run compiles for ~16 s here: the interrupts land 1, 4 and 8 s
    # into it, counting ~2 s of imports each time
    command = [sys.executable, "-m", "dam_scour", "run", "settled_bed", "--out", str(out),
               "--t-end", "0.05"]
    for after_s in (3.0, 5.0, 6.0):
        job = subprocess.Popen(command, env=env, stderr=subprocess.PIPE, text=True)
        time.sleep(after_s)
        assert job.poll() is None, "compiled before the signal: nothing tested"
        job.send_signal(signal.SIGTERM)
        t0 = time.monotonic()
        _, err = job.communicate(timeout=60)
        # a compilation step runs to its end before the interrupt is seen: seconds
        assert time.monotonic() - t0 < 10
        assert job.returncode == 130 and err == "interrupted: nothing was written\n", err
        assert not out.exists()
    r = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert (out / "run.nc").exists()
