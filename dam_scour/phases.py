"""The phase of a particle, an integer the scene, the engine, the sediment model and the
diagnostics all read: defined once here, below every layer that uses it."""

WATER = 0
SEDIMENT = 1
PHASES = {"water": WATER, "sediment": SEDIMENT}
