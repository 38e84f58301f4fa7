"""The SPH engine: kernel, equation of state, cells and neighbour list, pair sums,
integrators and the time loop (docs/model.md)."""
