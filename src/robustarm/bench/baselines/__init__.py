"""Hand-written baselines: the same arithmetic as robustarm's loops, written out by hand.

These are deliberate copies, kept only to measure robustarm against: nothing in robustarm
imports them. Each module writes one loop for one arm (two-link, SCARA) with the computed-torque
or the robust unit-vector law (online ρ) and RK4, in compiled numba and in plain NumPy.
"""
