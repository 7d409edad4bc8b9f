# Requirement: SI <-> lattice conversions round-trip exactly (to rounding) for every quantity,
# and the scene loader + checker reproduce the paper's derived numbers (SPEC.md §2).
lbdem_add_case(NAME units SOURCES test_units.cpp LABELS fast TIMEOUT 60)
