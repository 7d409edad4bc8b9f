# Poiseuille flow between halfway bounce-back walls: force-driven (BGK order and slip, TRT exact,
# float vs double) and pressure-driven through Zou–He boundaries (SPEC.md §4, issue 3 item 1, 6, 8).
lbdem_add_case(NAME poiseuille SOURCES poiseuille_test.cpp LABELS fast TIMEOUT 300)
