//! Energy: a double pendulum with RK4 at dt 1e-4 keeps E to 1e-6 over 10 s.

use pantin_core::articulated::lab::{Config, Lab, Method};
use pantin_core::articulated::model::Mechanism;
use pantin_core::articulated::sim::Integrator;

#[test]
fn a_double_pendulum_keeps_its_energy_with_rk4() {
    let _serial = crate::serial();
    let config = Config {
        dt: 1e-4,
        integrator: Integrator::Rk4,
        initial_angle: 1.2,
        ..Config::default()
    };
    let mut lab = Lab::mechanism(
        &Mechanism::Chain(2),
        false,
        9.81,
        0.0,
        config,
        &[Method::Aba, Method::Crba],
    )
    .unwrap();
    lab.step(100_000);
    for k in 0..2 {
        let r = lab.readout(k);
        assert!(
            r.energy_drift.abs() < 1e-6,
            "{}: E(10 s)/E0 − 1 = {:.3e}",
            r.method.name(),
            r.energy_drift
        );
        eprintln!(
            "{}: E(10 s)/E0 − 1 = {:.3e}",
            r.method.name(),
            r.energy_drift
        );
    }
}

/// The walk's skeleton hanging free (no joint limits, no damping): symplectic Euler at
/// dt 1e-3 spins a light body up until the run stops, with the reason and what to change;
/// RK4 at the same dt keeps the energy.
#[test]
fn the_hanging_skeleton_stops_under_symplectic_euler_and_holds_under_rk4() {
    let _serial = crate::serial();
    use pantin_core::common::physics::build::{build, BuildOptions};
    use pantin_core::ragdoll::cli::load_clip;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../web/public/motions/walk.bvh"
    );
    let clip = load_clip(path).expect("the motion library (npm test's set-up writes it)");
    let desc = build("walk", &clip, &BuildOptions::default()).unwrap();
    let run = |integrator| {
        let config = Config {
            integrator,
            ..Config::default()
        };
        let mut lab = Lab::skeleton(&desc, 9.81, 0.0, config, &[Method::Aba]).unwrap();
        lab.step(5000);
        lab.readout(0)
    };
    let euler = run(Integrator::SemiImplicitEuler);
    let msg = euler
        .failed
        .expect("symplectic Euler should stop within 5 s");
    assert!(
        msg.contains("choose RK4") && msg.contains("aba stopped at t ="),
        "{msg}"
    );
    let rk4 = run(Integrator::Rk4);
    assert!(rk4.failed.is_none(), "{:?}", rk4.failed);
    assert!(
        rk4.energy_drift.abs() < 1e-5,
        "RK4: E(5 s)/E0 − 1 = {:.2e}",
        rk4.energy_drift
    );
    eprintln!("{msg}\nRK4: E(5 s)/E0 − 1 = {:.2e}", rk4.energy_drift);
}
