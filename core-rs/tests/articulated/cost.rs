//! Cost against n: the measured log-log slopes between n = 25 and n = 200 (ratios of times
//! measured side by side, interleaved, best of five rounds; no absolute time is asserted).

use pantin_core::articulated::cli::{slope, time_method};
use pantin_core::articulated::lab::Method;
use pantin_core::articulated::model::{Mechanism, Model};

fn slopes(ball: bool, methods: &[Method]) -> Vec<f64> {
    let ns = [25usize, 50, 100, 200];
    let models: Vec<Model> = ns
        .iter()
        .map(|&n| Model::mechanism(&Mechanism::Chain(n), ball, 9.81))
        .collect();
    let mut best = vec![vec![f64::INFINITY; ns.len()]; methods.len()];
    for _round in 0..5 {
        for (k, &m) in methods.iter().enumerate() {
            for (j, model) in models.iter().enumerate() {
                let (ms, failed) = time_method(model, m, 0.004).unwrap();
                assert!(failed.is_none(), "{failed:?}");
                let ms = ms.unwrap();
                best[k][j] = best[k][j].min(ms);
            }
        }
    }
    best.iter()
        .map(|row| {
            slope(
                &ns.iter()
                    .copied()
                    .zip(row.iter().copied())
                    .collect::<Vec<_>>(),
            )
            .unwrap()
        })
        .collect()
}

#[test]
fn aba_and_baraff_are_linear_and_the_dense_solve_is_not() {
    let _serial = crate::serial();
    let methods = [Method::Aba, Method::Baraff, Method::Crba];
    let hinge = slopes(false, &methods);
    let ball = slopes(true, &methods);
    eprintln!(
        "slopes 25..200, hinge chain: aba {:.2}, baraff {:.2}, crba {:.2}",
        hinge[0], hinge[1], hinge[2]
    );
    eprintln!(
        "slopes 25..200, ball chain:  aba {:.2}, baraff {:.2}, crba {:.2}",
        ball[0], ball[1], ball[2]
    );
    for (s, what) in [(hinge, "hinge"), (ball, "ball")] {
        assert!(
            s[0] <= 1.3,
            "ABA's slope on a {what} chain is {:.2} (> 1.3)",
            s[0]
        );
        assert!(
            s[1] <= 1.3,
            "Baraff's slope on a {what} chain is {:.2} (> 1.3)",
            s[1]
        );
        assert!(
            s[2] >= 2.0,
            "the dense solve's slope on a {what} chain is {:.2} (< 2)",
            s[2]
        );
    }
}
