"""Plots in robustarm's style (Okabe–Ito colours, SI units on every axis, matplotlib's object API):
one run's (:mod:`robustarm.output.plots.run`) and a comparison's overlays
(:mod:`robustarm.output.plots.compare`)."""
