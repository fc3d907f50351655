"""robustarm's benchmark suite (``robustarm bench``; the runner is :mod:`robustarm.bench.run`):
robustarm's engines timed beside the hand-written loops of :mod:`robustarm.bench.baselines`
and, where installed, MuJoCo (the ``bench`` extra). No timing is asserted anywhere."""
