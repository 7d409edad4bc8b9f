# Requirement: every invalid scene is rejected by `lbdem check` with exit code 2 and a message
# naming the JSON path and the rule (SPEC.md §6); every scene in scenes/ passes.
lbdem_add_case(NAME bad_scenes SOURCES test_bad_scenes.cpp LABELS fast TIMEOUT 120)
