// Simulation module: see sim/*.h.
