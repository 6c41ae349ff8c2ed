//! The page's push test, run in slices (`balance::sliced`), gives exactly the push test of the
//! CLI (`report::push_test`): the same trials, the same bisection, whatever the slice size.

use pantin_core::balance::report::{push_test, PushTest};
use pantin_core::balance::sliced::PushTestRun;
use pantin_core::balance::Controller;

use super::{body, config};

#[test]
fn the_sliced_push_test_equals_the_clis_for_any_slice() {
    let mut t = PushTest::eight(0.2, "chest");
    t.directions = vec![0.0, 90.0];
    t.max = 400.0;
    t.iters = 3;
    let c = config(Controller::Ankle);
    let whole = push_test(&c, &body(), &t).unwrap();
    for slice in [997, 20_000] {
        let mut run = PushTestRun::new(c.clone(), body(), t.clone());
        let mut calls = 0;
        let mut last = -1.0;
        while !run.run(slice).unwrap() {
            calls += 1;
            assert!(run.progress() >= last, "progress goes back");
            last = run.progress();
            assert!(calls < 100_000, "the sliced test never ends");
        }
        assert_eq!(run.progress(), 1.0);
        assert_eq!(run.result(), whole, "slices of {slice} steps");
        assert!(calls > 1, "slices of {slice} steps: one call ran it all");
    }
    // two directions, each bisected: the largest forces are multiples of the resolution
    let rows = whole["directions"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for r in rows {
        let f = r["largest"].as_f64().unwrap();
        assert!(
            (0.0..=400.0).contains(&f) && (f / 50.0).fract() == 0.0,
            "{r}"
        );
    }
}
