"""Exact core: the expression grammar, masks, schemes, the catalogue and the error types.

Pure Python with sympy and fractions; nothing here imports numpy-heavy layers, prints or
reads files. Every layer above converts what a user names into a scheme through
:mod:`subdiv.core.convert`.
"""
