# Taylor–Green vortex decay in a periodic box: fitted viscosity and spatial order under
# diffusive scaling (SPEC.md §4, issue 3 item 3).
lbdem_add_case(NAME taylor_green SOURCES taylor_green_test.cpp LABELS fast TIMEOUT 300)
