# Coulomb friction and rotation: sliding → rolling, incline stick/slip threshold, oblique
# impact in the gross sliding regime (issue 4, points 4 and 5).
lbdem_add_case(NAME dem_friction SOURCES test_dem_friction.cpp LABELS fast TIMEOUT 300)
