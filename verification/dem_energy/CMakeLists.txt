# Undamped frictionless contacts: energy error of one collision vs δt, drift over 10⁴
# collisions in a box, time reversibility (issue 4, point 3).
lbdem_add_case(NAME dem_energy SOURCES test_dem_energy.cpp LABELS fast TIMEOUT 300)
