# Couette flow between two moving halfway bounce-back walls (eq. 16): exact linear profile.
lbdem_add_case(NAME couette SOURCES couette_test.cpp LABELS fast TIMEOUT 120)
