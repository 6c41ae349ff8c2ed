//! Motion graph chapter (`motion_graph`): the aligned frame distance and its matrix, the
//! transitions and the pruned graph, blending, the walker (determinism, steering, foot
//! locking) and the messages on bad input. Data: the CMU walks of the BVH corpus
//! (`$PANTIN_SHARED/data/mocap`, default `../shared`) and the motion library
//! (`web/public/motions`, written by the set-up).

#[path = "motion_graph/data.rs"]
mod data;
#[path = "motion_graph/distance.rs"]
mod distance;
#[path = "motion_graph/graph.rs"]
mod graph;
#[path = "common/pantin_cli.rs"]
mod pantin_cli;
#[path = "motion_graph/walk.rs"]
mod walk;
#[path = "common/xorshift.rs"]
mod xorshift;
