"""The rigid-body recursions (RNEA, CRBA, ABA, Coriolis) over a packed tree, as scalar kernels.

:func:`~robustarm.models.tree.recursions.tree_pack.pack_tree` flattens a tree into one array;
the recursions read it. They are never run for speed in Python: :mod:`robustarm.codegen.tape`
runs them once on recorded values and prints straight-line C (the engine's and ``export``'s).
"""
