//! The three in-house methods give the same joint accelerations (float64), and the RNEA
//! inverts the ABA.

use pantin_core::articulated::baraff::MaxState;
use pantin_core::articulated::baraff::Stabilise;
use pantin_core::articulated::dynamics::{aba, crba, crba_forward, rnea, world_bodies, Workspace};
use pantin_core::articulated::sim::{Integrator, MaxSim};

use super::random::{state, tree, Rng};

fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(1e-300f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn aba_crba_and_baraff_agree_on_random_trees() {
    let _serial = crate::serial();
    let mut rng = Rng::new(7);
    let mut worst = [0.0f64; 3];
    for trial in 0..60 {
        let n = 1 + (rng.uniform() * 30.0) as usize;
        let model = tree(&mut rng, n);
        let (q, qd, tau) = state(&mut rng, &model);
        let mut ws = Workspace::new(&model);
        let mut a1 = vec![0.0; model.nv];
        aba(&model, &q, &qd, &tau, &[], &mut ws, &mut a1);
        let mut a2 = vec![0.0; model.nv];
        crba_forward(&model, &q, &qd, &tau, &[], &mut ws, &mut a2).unwrap();
        let mut bodies = Vec::new();
        world_bodies(&model, &q, &qd, &mut bodies);
        let mut sim = MaxSim::new(
            &model,
            MaxState::from_bodies(&bodies),
            Integrator::SemiImplicitEuler,
            Stabilise::None,
            0.0,
        );
        let a3 = sim.qdd_now(&model, &tau, &qd).unwrap();
        let mut back = vec![0.0; model.nv];
        rnea(&model, &q, &qd, &a1, &[], &mut ws, &mut back);
        let e = [rel_err(&a1, &a2), rel_err(&a1, &a3), rel_err(&tau, &back)];
        for k in 0..3 {
            worst[k] = worst[k].max(e[k]);
        }
        assert!(
            e.iter().all(|x| *x < 1e-9),
            "trial {trial} (n = {n}): aba–crba {:.2e}, aba–baraff {:.2e}, rnea(aba) − τ {:.2e}",
            e[0],
            e[1],
            e[2]
        );
    }
    eprintln!(
        "worst relative differences: aba–crba {:.2e}, aba–baraff {:.2e}, rnea(aba) − τ {:.2e}",
        worst[0], worst[1], worst[2]
    );
}

#[test]
fn the_mass_matrix_is_symmetric_positive_definite_and_gives_the_kinetic_energy() {
    let _serial = crate::serial();
    let mut rng = Rng::new(11);
    for _ in 0..20 {
        let n = 1 + (rng.uniform() * 20.0) as usize;
        let model = tree(&mut rng, n);
        let (q, qd, _) = state(&mut rng, &model);
        let mut ws = Workspace::new(&model);
        crba(&model, &q, &mut ws);
        let nv = model.nv;
        let mut ke = 0.0;
        for i in 0..nv {
            for j in 0..nv {
                assert!((ws.mass[i * nv + j] - ws.mass[j * nv + i]).abs() < 1e-12);
                ke += 0.5 * qd[i] * ws.mass[i * nv + j] * qd[j];
            }
        }
        let mut bodies = Vec::new();
        world_bodies(&model, &q, &qd, &mut bodies);
        let (k, _) = pantin_core::articulated::dynamics::energy(&model, &bodies);
        assert!(
            (ke - k).abs() < 1e-10 * k.max(1.0),
            "½ q̇ᵀHq̇ = {ke}, Σ body KE = {k}"
        );
    }
}
