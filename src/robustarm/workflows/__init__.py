"""What a command does, as functions: run an experiment (:mod:`~robustarm.workflows.run`), compare
controllers, reproduce the seed's figures, describe a design (``info``), derive a robot's equations,
and Monte Carlo / sweep campaigns (:mod:`~robustarm.workflows.campaign`)."""
