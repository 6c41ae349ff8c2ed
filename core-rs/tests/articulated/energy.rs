//! Energy: a double pendulum with RK4 at dt 1e-4 keeps E to 1e-6 over 10 s.

use pantin_core::articulated::lab::{Config, Lab, Method};
use pantin_core::articulated::model::Mechanism;
use pantin_core::articulated::sim::Integrator;

#[test]
fn a_double_pendulum_keeps_its_energy_with_rk4() {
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
