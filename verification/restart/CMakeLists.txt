# Requirement (issue 12 items 4 and 6, SPEC.md §6): `lbdem run --checkpoint-interval` and
# `--restart` continue a run bit for bit (a DEM scene with bonds and servo walls, a coupled
# scene with bonds and moving grains); SIGTERM writes a checkpoint and an "interrupted" summary
# and the restart completes as the uninterrupted run; a checkpoint of another scene, a
# corrupted or truncated one are refused with exit 2 and a message.
lbdem_add_case(NAME restart SOURCES test_restart.cpp test_refusals.cpp LABELS fast TIMEOUT 600)
