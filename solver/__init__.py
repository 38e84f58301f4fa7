"""Two-phase (water + saturated sediment) weakly compressible SPH solver, 2-D.

The model is specified in shared/design/PHYSICS.md; equation tags (S1...) in the
code refer to that document.
"""

__version__ = "0.1.0"
