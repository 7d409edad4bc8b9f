# Drafting, kissing and tumbling of two settling discs against Uhlmann 2005 (issue 9,
# verification item 3): event times, the trailing disc's u_max and the lateral drift before
# kissing. Fast: d = 16 dx; slow: d = 32 and 48 with the convergence of the event times.
lbdem_add_case(NAME dkt_uhlmann2005 SOURCES test_dkt.cpp LABELS fast coupled TIMEOUT 300 TARGET verify_dkt
  FILTER "-*Convergence*")
lbdem_add_case(NAME dkt_uhlmann2005_convergence SOURCES test_dkt.cpp LABELS slow TIMEOUT 7200 TARGET verify_dkt
  FILTER "*Convergence*")
add_executable(probe_dkt probe/probe_gap.cpp)
target_link_libraries(probe_dkt PRIVATE lbdem_verify lbdem_warnings)
