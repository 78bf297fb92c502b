"""``tririse bench``: the generated C against sympy's C printer, SymForce and numpy (a benchmark, not a test)."""
