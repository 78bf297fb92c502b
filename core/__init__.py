"""The ground floor: what every layer reads and nothing here imports from above.  sympy-free.

- ``layout``: the layout machinery (fields, codes, ranges, relations) and the rigid body's state layout;
  an airframe's own tables are in its folder (airframes/tricopter/tables.py);
- ``expr``: the expression tree of the conditions the tables declare;
- ``inputs``: the input errors (exit 2), the one check of a number, and the TOML reader;
- ``paths``: where the shipped data is.
"""
