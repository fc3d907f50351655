"""Symbolic derivation of serial-chain dynamics (sympy): chains with symbolic parameters, the
Lagrange formulation of §2.1, printing, and compilation to numeric functions.

The entry points are in :mod:`robustarm.workflows.derive`.
"""
