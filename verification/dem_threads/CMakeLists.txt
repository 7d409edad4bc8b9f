# Determinism: 1 and 2 OpenMP threads give bitwise identical trajectories; the linked-cell
# Verlet list gives the same result as the all-pairs reference search; health check (issue 4,
# point 7; SPEC §6).
lbdem_add_case(NAME dem_threads SOURCES test_dem_threads.cpp LABELS fast TIMEOUT 300)
