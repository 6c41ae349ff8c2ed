"""Chapter ``ragdoll``: the pybullet side of the ragdoll benchmark (:mod:`.bullet`, ``python -m
validation ragdoll bench``), the test fixture that makes a description from a BVH
(:mod:`.fixture`) and their tests."""
