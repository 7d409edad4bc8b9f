# Stability map of the D2Q9 fluid: largest stable lid Mach number against τ in a lid-driven
# cavity, BGK and TRT (issue 3 item 7). The full bisection is slow; a few points are fast.
lbdem_add_case(NAME lbm_stability SOURCES lbm_stability_test.cpp LABELS fast TIMEOUT 300
               FILTER "LbmStability.*:-LbmStability.FullMap")
lbdem_add_case(NAME lbm_stability_map SOURCES lbm_stability_test.cpp LABELS slow TIMEOUT 3600
               TARGET verify_lbm_stability FILTER "LbmStability.FullMap")
