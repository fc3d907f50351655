"""Rigid-body trees through Pinocchio: built from a URDF or a programmatic
:class:`~robustarm.models.tree.chain.BodyChain` (:mod:`~robustarm.models.tree.build`), the
:class:`~robustarm.models.tree.model.PinocchioModel` adapter, wrong copies for the controller
(:mod:`~robustarm.models.tree.wrong_copy`), and the two-link and SCARA trees of the seed."""
