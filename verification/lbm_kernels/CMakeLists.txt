# The fast fused kernel against the plain reference kernel, thread-count determinism, the
# health check, solid-node skipping and the per-link momentum exchange hook (issue 3 item 5).
lbdem_add_case(NAME lbm_kernels SOURCES lbm_kernels_test.cpp LABELS fast TIMEOUT 120)
