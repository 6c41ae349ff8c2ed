//! Chapter `balance`: standing balance of the DeepMimic humanoid (simbicon's 3D biped,
//! [`crate::simbicon::body3d`], its sole-corner ground contact and integrator).
//!
//! - [`indicators`]: the slide's indicators — the support polygon (convex hull of the sole
//!   corners in contact), its centre, the signed stability margin, the centre of pressure,
//!   the capture point of the linear inverted pendulum;
//! - [`pose`]: the PD gains (pd_tracking's kp = ω²·I, kd = 2ζω·I, torque limits per kg), the
//!   PD law, the COM Jacobian, the leg's inverse kinematics;
//! - [`stander`]: the controllers (none, ankle, hip, step, optimise), the state machine of
//!   the slide (double support → shift weight → lift a foot → single support → put it down),
//!   pushes, falls;
//! - [`report`]: a run's JSON and the push test; [`cli`] the command `pantin balance`.

pub mod cli;
pub mod indicators;
pub mod lab;
mod params;
pub mod pose;
pub mod report;
pub mod sliced;
pub mod stander;

pub use params::{Config, Controller, Push, CONTROLLERS, PARAMS, PUSH_BODIES};
pub use stander::{Stander, State};
