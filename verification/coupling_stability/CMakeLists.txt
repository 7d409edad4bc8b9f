# The coupling's stability map (issue 9 Verification 7): a settling disc over rho_s/rho_f and tau,
# with and without force averaging, per coupling scheme (LBDEM_COUPLING_SCHEME restricts it to
# one). 216 short runs per scheme: slow.
lbdem_add_case(NAME coupling_stability SOURCES test_coupling_stability.cpp LABELS slow TIMEOUT 7200
               FILTER "*Map")
# The compiled map against the committed CSVs (what `lbdem check` refuses by): fast.
lbdem_add_case(NAME coupling_stability_table TARGET verify_coupling_stability LABELS fast TIMEOUT 60
               FILTER "*CompiledTableEqualsCsv")
