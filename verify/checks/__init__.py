"""The checks of the generated C: equivalence with the oracle, the embedded target (PIL), fuzzing, and
the closed-loop agreement of C and numpy."""
