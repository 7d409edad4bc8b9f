# The coupling schemes side by side (SPEC.md §1.4, issue 9): the partially saturated method's
# solid fraction and kernel, and per scheme the momentum balance, the drag of the square array,
# Galilean invariance and the force noise of a settling disc. LBDEM_COUPLING_SCHEME (set by
# ci/verify.sh --coupling NAME) restricts the per-scheme tests to one scheme.
lbdem_add_case(NAME coupling_schemes SOURCES test_psm_kernel.cpp test_coupling_schemes.cpp test_square_array.cpp
               LABELS fast coupled TIMEOUT 300 FILTER "-*SquareArray*")
# The square array for c = 0.05 … 0.5 (issue 9 Verification 4), one ctest test per scheme: the 32-
# and 64-node cells in the fast tier, with the staircase's share of the bounce-back error; the
# bounce-back schemes' 128-node cell in the slow tier.
foreach(scheme bounce_back_non_shell galilean_invariant psm ladd_shell)
  lbdem_add_case(NAME coupling_schemes_drag_${scheme} TARGET verify_coupling_schemes LABELS fast coupled
                 TIMEOUT 300 FILTER "*SquareArray.Sweep/${scheme}")
endforeach()
lbdem_add_case(NAME coupling_schemes_drag_staircase TARGET verify_coupling_schemes LABELS fast coupled
               TIMEOUT 300 FILTER "*SquareArray.Staircase/*:*SquareArrayTable*")
lbdem_add_case(NAME coupling_schemes_drag_fine TARGET verify_coupling_schemes LABELS slow coupled
               TIMEOUT 7200 FILTER "*SquareArray.FineBounceBack/*")
