"""The C generator: laws and models as C99, one emitter for both users of it.

``robustarm export`` writes a controller's library from it (:mod:`.source`), and the compiled
engine (:mod:`robustarm.fast`) includes that same library, byte for byte, in the closed loop
it builds around a plant emitted by the same model emitters (:mod:`.plant_c`).
"""
