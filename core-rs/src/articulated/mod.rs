//! Chapter `articulated`: the two algorithms of the slide "Physique : Newton + contraintes",
//! written out next to the papers, and a dense reference.
//!
//! - [`dynamics::aba`]: Featherstone's articulated-body algorithm (reduced coordinates, O(n));
//! - [`baraff`]: Baraff's linear-time Lagrange multipliers (maximal coordinates, O(n));
//! - [`dynamics::crba_forward`]: the joint-space mass matrix by the composite-rigid-body
//!   algorithm and a Cholesky solve (O(n³): the cost model of rapier's multibody);
//! - [`rapier`]: rapier's multibody and impulse joints on the same mechanism, for comparison.
//!
//! [`model`] builds the mechanisms (chains, trees, the ragdoll chapter's skeletons), [`sim`]
//! steps them (symplectic Euler, RK4), [`lab`] runs several methods side by side with the
//! read-outs of the page (energy, joint drift, cost), [`setup`] makes a lab from the
//! parameter table's values, [`cli`] is `pantin articulated`.

pub mod baraff;
pub mod cli;
pub mod dynamics;
pub mod lab;
pub mod model;
mod params;
pub mod random;
pub mod rapier;
pub mod setup;
pub mod sim;
pub mod small;
pub mod spatial;

pub use lab::{Lab, Method};
pub use model::{Mechanism, Model};
pub use params::PARAMS;
