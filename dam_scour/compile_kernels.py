"""The child process that compiles a scene's kernels into Numba's cache
(engine/precompile.ensure_cached starts it): it builds the run from a scene file and
takes a few steps, so that every kernel the run calls is compiled and cached."""

import sys

from dam_scour.engine.precompile import WARM_UP_STEPS
from dam_scour.run import start


def main(scene_file):
    sim = start(scene_file, precompile=False).sim
    sim.prime()
    for _ in range(WARM_UP_STEPS):
        sim.step()


if __name__ == "__main__":
    main(sys.argv[1])
