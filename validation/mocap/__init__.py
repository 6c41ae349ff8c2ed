"""Chapter ``mocap``: the independent numpy BVH reader and forward kinematics
(:mod:`.bvh_fk`), checked against the core's FK over the BVH corpus and, for the DeepMimic clips
converted by scripts/deepmimic_bvh.py, against pybullet's own FK."""
