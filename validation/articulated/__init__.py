"""Chapter ``articulated``: the independent oracle of ``pantin articulated dynamics``: the
mechanism rebuilt as a pybullet multibody (:mod:`.bullet`), its tests against the CLI's mass
matrix, bias and the three in-house accelerations, and the pybullet forward-simulation benchmark
(:mod:`.bench`, ``python -m validation articulated bench``)."""
