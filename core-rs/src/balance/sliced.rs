//! The push test in slices, for the page (a few thousand steps per timer tick, so the tab never
//! freezes): the trials and the bisection of [`report::largest`] and [`report::push_test`], one
//! trial at a time, with the same result — the tests compare the two.

use serde_json::Value;

use super::params::{Config, Push};
use super::report::{self, PushTest};
use super::stander::Stander;
use crate::simbicon::body3d::Body3d;

/// A trial of the push test: a fresh character pushed in `direction` (degrees) by `force` N,
/// and the step count it runs to (the push, then `after` s to recover). As [`report::recovers`].
pub fn trial(
    base: &Config,
    body: &Body3d,
    t: &PushTest,
    direction: f64,
    force: f64,
    seed: u64,
) -> Result<(Stander, u64), String> {
    let mut c = base.clone();
    c.seed = seed;
    let a = direction.to_radians();
    c.pushes = vec![Push {
        time: t.start,
        force: [force * libm::cos(a), 0.0, force * libm::sin(a)],
        duration: t.duration,
        body: t.body.clone(),
    }];
    let s = Stander::with_body(c, body.clone())?;
    let n = ((t.start + t.duration + t.after) / s.config.dt).round() as u64;
    let end = s.w.steps + n;
    Ok((s, end))
}

/// Where the bisection of one (direction, seed) is.
#[derive(Clone, Copy, Debug)]
enum Phase {
    /// Trying the largest force first.
    Max,
    /// Halving [lo, hi]: the iterations done.
    Halving { lo: f64, hi: f64, done: u32 },
}

/// The push test, run trial by trial.
pub struct PushTestRun {
    base: Config,
    body: Body3d,
    test: PushTest,
    /// The (direction, seed) being bisected, as an index into directions × seeds.
    case: usize,
    phase: Phase,
    running: Option<(Stander, u64, f64)>,
    /// The largest force recovered per case, in order.
    found: Vec<f64>,
    trials: u64,
}

impl PushTestRun {
    pub fn new(base: Config, body: Body3d, test: PushTest) -> PushTestRun {
        PushTestRun {
            base,
            body,
            test,
            case: 0,
            phase: Phase::Max,
            running: None,
            found: vec![],
            trials: 0,
        }
    }

    fn cases(&self) -> usize {
        self.test.directions.len() * self.test.seeds.len()
    }

    pub fn done(&self) -> bool {
        self.case >= self.cases()
    }

    /// Trials finished over trials in all (at most: a case that recovers the largest force
    /// takes one).
    pub fn progress(&self) -> f64 {
        let per = 1 + self.test.iters as usize;
        let all = (self.cases() * per).max(1);
        (self.trials as f64 / all as f64).min(1.0)
    }

    /// The force the current phase tries.
    fn force(&self) -> f64 {
        match self.phase {
            Phase::Max => self.test.max,
            Phase::Halving { lo, hi, .. } => 0.5 * (lo + hi),
        }
    }

    /// Takes the outcome of a trial at `force` into the bisection.
    fn judge(&mut self, force: f64, recovered: bool) {
        self.trials += 1;
        let iters = self.test.iters;
        let next = match self.phase {
            Phase::Max if recovered => None,
            Phase::Max => Some(Phase::Halving {
                lo: 0.0,
                hi: self.test.max,
                done: 0,
            }),
            Phase::Halving { lo, hi, done } => {
                let (lo, hi) = if recovered { (force, hi) } else { (lo, force) };
                Some(Phase::Halving {
                    lo,
                    hi,
                    done: done + 1,
                })
            }
        };
        match next {
            None => self.finish(self.test.max),
            Some(Phase::Halving { lo, done, .. }) if done >= iters => self.finish(lo),
            Some(p) => self.phase = p,
        }
    }

    fn finish(&mut self, largest: f64) {
        self.found.push(largest);
        self.case += 1;
        self.phase = Phase::Max;
    }

    /// Runs up to `steps` simulation steps of trials; true once the test is done.
    pub fn run(&mut self, steps: u64) -> Result<bool, String> {
        let mut left = steps;
        while !self.done() && left > 0 {
            if self.running.is_none() {
                let nd = self.test.directions.len();
                let d = self.test.directions[self.case % nd];
                let seed = self.test.seeds[self.case / nd];
                let f = self.force();
                let (s, n) = trial(&self.base, &self.body, &self.test, d, f, seed)?;
                self.running = Some((s, n, f));
            }
            let (s, n, f) = self.running.as_mut().expect("a trial runs");
            let k = left.min(*n - s.w.steps.min(*n));
            for _ in 0..k {
                if s.ended() {
                    break;
                }
                s.step();
            }
            left -= k.max(1).min(left);
            if s.ended() || s.w.steps >= *n {
                let (recovered, force) = (!s.ended(), *f);
                self.running = None;
                self.judge(force, recovered);
            }
        }
        Ok(self.done())
    }

    /// The result, as [`report::push_test`] gives it (the same fields); directions not yet
    /// bisected are left out.
    pub fn result(&self) -> Value {
        let nd = self.test.directions.len();
        let ns = self.test.seeds.len();
        let per_seed: Vec<Vec<f64>> = (0..nd)
            .take_while(|&d| (0..ns).all(|s| s * nd + d < self.found.len()))
            .map(|d| (0..ns).map(|s| self.found[s * nd + d]).collect())
            .collect();
        report::push_test_json(&self.base, &self.test, &per_seed)
    }
}
