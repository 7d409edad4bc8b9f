# Accuracy against cost (issue 9 Verification 8): per coupling scheme and resolution, the error of
# the settling terminal velocity, of the square array's K at c = 0.2 and of the DKT kissing time
# against wall time, CPU time and fluid node updates; a table and a Pareto plot (plot.py). Slow.
lbdem_add_case(NAME accuracy_cost SOURCES test_accuracy_cost.cpp LABELS slow TIMEOUT 7200)
