"""The harness below the physics: what every package of the toolkit needs to
run a computation and report it, and nothing physical.

Modules: ``options`` (exit codes, number and range parsing: the option layer
of every command line), ``files`` (result files: checked first, written
atomically, never overwritten by accident), ``store`` (the one HDF5 store of
scan tables and branches: atomic, format-checked), ``jsonable`` (the JSON
convention), ``blas`` (one BLAS thread for small dense solves), ``tables``
(the README's generated tables and their comparison as numbers),
``settings`` (the validated base of every package's frozen Settings: one
rule set for counts, numbers, bounds and messages).
Imports nothing of the physics packages (tests/test_layout.py).
"""
