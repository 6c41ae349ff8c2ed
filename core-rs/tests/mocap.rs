//! Mocap chapter (`mocap`): the BVH parser on the test corpus, its edge cases and a property
//! test, and the skeleton (forward kinematics, units, clips).

#[path = "mocap/bvh_corpus.rs"]
mod bvh_corpus;
#[path = "mocap/bvh_edge.rs"]
mod bvh_edge;
#[path = "mocap/bvh_fuzz.rs"]
mod bvh_fuzz;
#[path = "mocap/bvh_invariants.rs"]
mod bvh_invariants;
#[path = "mocap/skeleton.rs"]
mod skeleton;
#[path = "common/xorshift.rs"]
mod xorshift;
