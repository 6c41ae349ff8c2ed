//! Motion graph chapter (`motion_graph`): Kovar, Gleicher & Pighin, "Motion Graphs"
//! (SIGGRAPH 2002), on the motion library or on the user's BVH files of one skeleton.
//!
//! The pipeline, one file each:
//! - [`db`]: the clips of one skeleton, in metres and Y-up, resampled to one frame rate, their
//!   joint positions by forward kinematics (the point clouds), foot contacts;
//! - [`distance`]: the frame distance (windows of k frames, weighted joints, the optimal rigid
//!   2D alignment about the vertical in closed form) and the whole matrix by running sums
//!   along its diagonals;
//! - [`graph`]: transitions (local minima of the matrix under a threshold), the graph (nodes
//!   at the frames where a transition leaves or lands, clip edges between them, transition
//!   edges), pruning to the largest strongly connected component (iterative Tarjan);
//! - [`blend`]: a transition's frames (root aligned, joints slerped with Kovar's smooth
//!   weight), the largest joint jump per frame across transitions and inside the clips;
//! - [`walk`]: a walker on the pruned graph: a seeded random walk, steering toward a point by
//!   branch and bound over graph paths, path editing (bending the root path within a curvature
//!   limit) with foot locking by two-bone IK, foot skate measured;
//! - [`cli`]: `pantin motion_graph` (native only).
//!
//! Design room for later work (`hit`: an exit to physics and a re-entry by pose search): the
//! walker's state is one frame of a known edge plus two ground-plane transforms, so an exit
//! needs only the current pose (`Walker::pose`), and a re-entry is a search over the database
//! frames with the same aligned distance ([`distance::align`]) from a pose that is not in it.

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;

pub mod blend;
pub mod db;
pub mod distance;
pub mod graph;
pub mod params;
pub mod walk;

/// The point type of the clouds (glam's, re-exported so that callers name the same crate).
pub use glam::DVec3;

pub use db::{Database, Source};
pub use graph::{Graph, MotionGraph};
pub use params::{Config, PARAMS, WEIGHTS};
pub use walk::Walker;
