"""The designed controller as a dependency-free real-time C library (``robustarm export``).

One concern per module: :mod:`.symbolic` (a model's kernels run on sympy symbols, printed as C
with common subexpressions), :mod:`.model_c` (the controller's model B̂, Ĉ, ĝ, friction, Y as
C functions), :mod:`.laws` (one emitter per control law), :mod:`.source` (the header with the
provenance and the .c file), :mod:`.build_files` (Makefile, CMakeLists.txt, main.c),
:mod:`.check` (compile, load with ctypes, run the closed loop against the Python law) and
:mod:`.command` (the command's workflow). docs/export.md is the user's page.
"""
