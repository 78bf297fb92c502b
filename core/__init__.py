"""The ground floor: what every layer reads and nothing here imports from above.  sympy-free.

- ``layout``: the struct and vector layouts, status and saturation codes, and limits, from which
  the generated header, the ctypes mirrors, the numpy oracle and the loaders all render or read;
- ``params``: the vehicle parameter model and its loader (TOML), and the input errors (exit 2);
- ``paths``: where the shipped data is.
"""
