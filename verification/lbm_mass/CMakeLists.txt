# Mass and momentum conservation of the D2Q9 fluid over 10⁴ steps (issue 3 item 4).
lbdem_add_case(NAME lbm_mass SOURCES lbm_mass_test.cpp LABELS fast TIMEOUT 120)
