//! Chapter `balance`: the indicators (COM, support polygon, centre of pressure, capture
//! point) against independent computations and the linear inverted pendulum; the
//! controllers under pushes; the one-foot state machine; bad input. Where an ordering the
//! issue asks for is not reached, the test is named for it and asserts what happens instead.

#[path = "common/pantin_cli.rs"]
mod pantin_cli;

use pantin_core::balance::{Config, Controller, Stander};
use pantin_core::common::physics::build::RagdollDesc;
use pantin_core::simbicon::body3d::Body3d;

pub fn desc() -> RagdollDesc {
    pantin_core::simbicon::cli3d::load_desc(None)
        .expect("the motion library's walk clip (npm test's set-up writes it)")
}

pub fn body() -> Body3d {
    Body3d::new(&desc(), 9.81).unwrap()
}

pub fn config(controller: Controller) -> Config {
    Config {
        controller,
        ..Config::default()
    }
}

pub fn stander(c: Config) -> Stander {
    Stander::with_body(c, body()).unwrap()
}

#[path = "balance/indicators.rs"]
mod indicators;

#[path = "balance/controllers.rs"]
mod controllers;

#[path = "balance/cli.rs"]
mod cli;

#[path = "balance/sliced.rs"]
mod sliced;
