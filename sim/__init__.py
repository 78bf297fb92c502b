"""The closed-loop simulation of a scenario with the generated C in the loop (``tririse simulate``,
``compare``, ``montecarlo``): scenarios, the C harness, metrics, figures, campaigns."""
