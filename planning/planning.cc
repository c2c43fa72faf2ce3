// Planning module: see planning/*.h.
