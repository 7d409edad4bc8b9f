# check and run agree on overlaps (issue 12, what fails 4): the expected largest overlap
# (scene/overlaps.hpp) against a single undamped drop's exact one and a collapsing 200-disc
# column with Table 1's soft kn.
lbdem_add_case(NAME dem_impact SOURCES test_dem_impact.cpp LABELS fast TIMEOUT 300)
