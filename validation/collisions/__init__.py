"""Chapter ``collisions``: an independent pure-Python reference of the five-lane scene
(:mod:`.reference`: the exact bouncing ball, the projection lane's rebound bounds derived from
symplectic Euler's invariant, the thin wall's swept and discrete lanes) and its tests against the
native CLI (``pantin collisions``)."""
