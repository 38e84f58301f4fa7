"""The same compiled kernels in every run, whatever the state of Numba's cache.

The pair-sum kernels are compiled with fastmath, whose reassociation lets LLVM vectorise
the sums over neighbours (steps 1.6-1.9x faster at dp = 5 mm, docs/performance.md). A
parallel kernel compiled in the running process and the same kernel loaded from the
on-disk cache are not optimised alike (Numba issue 10617), so with reassociation their
sums round differently: a run that compiled its kernels differed from one that loaded
them by 1e-13 to 1e-9 in its first step, and the chaotic flow then carried the difference
into the scour. Loading a cached kernel in a process that has compiled it does not help
(the loaded code links to the compiled parallel part), so a run whose kernels are not in
the cache has a child process compile them (a few steps of the same scene), and loads them
from the cache itself. Where the cache cannot be written, the run compiles its own, and
its results are those of a compiled run.
"""

import logging
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import NamedTuple

import numpy as np
from numba import types
from numba.np import numpy_support

log = logging.getLogger(__name__)

WARM_UP_STEPS = 2  # the steps that call every reassociating kernel once
# the child's module, in the run layer above the engine (it builds a run from a scene)
CHILD = "dam_scour.compile_kernels"


class Kernels(NamedTuple):
    """The fastmath kernels a scene's time loop calls, and the dtype of the record
    (physics.pair_fields) they are called with: one cache entry each per dtype."""
    functions: list
    record_dtype: str


def reassociating_kernels(model) -> Kernels:
    """The fastmath kernels a scene's time loop calls (engine/forces.py)."""
    from dam_scour.engine import forces

    kernels = [forces.interact]
    if model.leapfrog:
        kernels.append(forces.half_step_density_rate)
    elif model.trapezoid_density:
        kernels.append(forces.continuity_change)
    return Kernels(kernels, model.pair_fields)


def _has_entry(kernel, record) -> bool:
    """An entry of the kernel in Numba's cache, for its present source, whose signature
    takes a 2-D record of the given element type."""
    return any(any(isinstance(t, types.Array) and t.ndim == 2 and t.dtype == record
                   for t in signature)
               for signature, *_ in kernel._cache._cache_file._load_index())


def in_cache(kernels: Kernels) -> bool:
    """Every kernel has an entry in Numba's cache for its present source and record."""
    record = numpy_support.from_dtype(np.dtype(kernels.record_dtype))
    try:
        return all(_has_entry(k, record) for k in kernels.functions)
    except AttributeError:  # caching off (NUMBA_DISABLE_JIT, no cache): nothing to load
        return True


def ensure_cached(scene_yaml: str, kernels) -> None:
    """Have a child process compile the kernels of a scene into the cache, unless they
    are there already (`scene_yaml`: a runnable scene, output.runnable_scene_yaml)."""
    if in_cache(kernels):
        return
    with tempfile.TemporaryDirectory(prefix="dam_scour_precompile.") as tmp:
        scene = Path(tmp) / "scene.yaml"
        scene.write_text(scene_yaml)
        child = subprocess.Popen([sys.executable, "-m", CHILD, str(scene)],
                                 stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                 stderr=subprocess.PIPE, text=True)
        try:
            _, err = child.communicate()
        except BaseException:  # an interrupt: the child goes with the run
            child.kill()
            child.wait()
            raise
    if child.returncode != 0 or not in_cache(kernels):
        log.warning("the kernels could not be compiled into Numba's cache (%s): this run "
                    "compiles its own, and its last digits may differ from a cached run's",
                    (err or "").strip().splitlines()[-1:] or "not writable")
