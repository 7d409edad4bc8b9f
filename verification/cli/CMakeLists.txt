# Requirement: the CLI documents every option, `lbdem run` writes its outputs, the resolved scene
# reloads to itself, and a numerical blow-up ends with exit code 3 naming step, place, quantity.
lbdem_add_case(NAME cli SOURCES test_cli.cpp LABELS fast TIMEOUT 300)
