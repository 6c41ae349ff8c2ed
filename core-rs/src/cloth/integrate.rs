//! The integrators chapter's five methods (named by [`crate::integrators::Method`]), written
//! once more over whole state vectors: x and v are flat `f32` slices of any length, and the
//! acceleration a(x, v) is a callback filling a slice. The formulas are those of
//! `crate::integrators::step` line for line; only the scalar became a vector.

use crate::integrators::Method;

/// Work vectors of the multi-stage methods (allocated once, reused every step).
#[derive(Clone, Debug, Default)]
pub struct OdeScratch {
    a: Vec<f32>,
    xs: Vec<f32>,
    vs: Vec<f32>,
    sx: Vec<f32>,
    sv: Vec<f32>,
}

impl OdeScratch {
    fn fit(&mut self, n: usize) {
        for b in [
            &mut self.a,
            &mut self.xs,
            &mut self.vs,
            &mut self.sx,
            &mut self.sv,
        ] {
            b.resize(n, 0.0);
        }
    }
}

/// Advances (x, v) by one step `dt` (s) with `method`. `x_prev` is Verlet's x_{n−1}, read and
/// updated only by [`Method::Verlet`] (the caller starts it as x_0 − v_0 dt + ½ a_0 dt² and
/// keeps it consistent after any projection). `accel(x, v, a)` writes a(x, v) into `a`.
pub fn step_ode<F>(
    method: Method,
    x: &mut [f32],
    v: &mut [f32],
    x_prev: &mut [f32],
    dt: f32,
    s: &mut OdeScratch,
    mut accel: F,
) where
    F: FnMut(&[f32], &[f32], &mut [f32]),
{
    let n = x.len();
    s.fit(n);
    match method {
        Method::ExplicitEuler => {
            accel(x, v, &mut s.a);
            for i in 0..n {
                // x_{n+1} = x_n + v_n dt;  v_{n+1} = v_n + a(x_n, v_n) dt
                x[i] += v[i] * dt;
                v[i] += s.a[i] * dt;
            }
        }
        Method::SymplecticEuler => {
            accel(x, v, &mut s.a);
            for i in 0..n {
                // v_{n+1} = v_n + a(x_n, v_n) dt;  x_{n+1} = x_n + v_{n+1} dt
                v[i] += s.a[i] * dt;
                x[i] += v[i] * dt;
            }
        }
        Method::Verlet => {
            accel(x, v, &mut s.a);
            for i in 0..n {
                // x_{n+1} = 2 x_n − x_{n−1} + a(x_n, v_n) dt²
                let x_next = 2.0 * x[i] - x_prev[i] + s.a[i] * dt * dt;
                // v_{n+1} = (x_{n+1} − x_n) / dt
                v[i] = (x_next - x[i]) / dt;
                x_prev[i] = x[i];
                x[i] = x_next;
            }
        }
        Method::Rk2 => {
            let h = 0.5 * dt;
            accel(x, v, &mut s.a);
            for i in 0..n {
                // midpoint y + ½ dt k1
                s.xs[i] = x[i] + h * v[i];
                s.vs[i] = v[i] + h * s.a[i];
            }
            accel(&s.xs, &s.vs, &mut s.a);
            for i in 0..n {
                // y_{n+1} = y_n + dt f(midpoint)
                x[i] += dt * s.vs[i];
                v[i] += dt * s.a[i];
            }
        }
        Method::Rk4 => {
            let h = 0.5 * dt;
            // k1 = f(y_n)
            accel(x, v, &mut s.a);
            for i in 0..n {
                s.sx[i] = v[i];
                s.sv[i] = s.a[i];
                s.xs[i] = x[i] + h * v[i];
                s.vs[i] = v[i] + h * s.a[i];
            }
            // k2 = f(y_n + dt/2 k1)
            accel(&s.xs, &s.vs, &mut s.a);
            for i in 0..n {
                let (kx, kv) = (s.vs[i], s.a[i]);
                s.sx[i] += 2.0 * kx;
                s.sv[i] += 2.0 * kv;
                s.xs[i] = x[i] + h * kx;
                s.vs[i] = v[i] + h * kv;
            }
            // k3 = f(y_n + dt/2 k2)
            accel(&s.xs, &s.vs, &mut s.a);
            for i in 0..n {
                let (kx, kv) = (s.vs[i], s.a[i]);
                s.sx[i] += 2.0 * kx;
                s.sv[i] += 2.0 * kv;
                s.xs[i] = x[i] + dt * kx;
                s.vs[i] = v[i] + dt * kv;
            }
            // k4 = f(y_n + dt k3)
            accel(&s.xs, &s.vs, &mut s.a);
            let c = dt / 6.0;
            for i in 0..n {
                // y_{n+1} = y_n + dt/6 (k1 + 2 k2 + 2 k3 + k4)
                x[i] += c * (s.sx[i] + s.vs[i]);
                v[i] += c * (s.sv[i] + s.a[i]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrators::{step, Oscillator, System};

    /// On a one-dimensional undamped spring the vector methods follow the scalar ones of the
    /// integrators chapter (Verlet differs only in how it reports v, so compare x).
    #[test]
    fn matches_the_scalar_integrators() {
        let sys = System::Spring {
            k: 4.0,
            m: 1.0,
            c: 0.0,
        };
        let dt = 0.01f32;
        for m in Method::ALL {
            let mut o = Oscillator::new(&sys, 1.0, 0.0, f64::from(dt));
            let mut x = [1.0f32];
            let mut v = [0.0f32];
            let a0 = -4.0f32;
            let mut xp = [1.0 + 0.5 * a0 * dt * dt];
            let mut s = OdeScratch::default();
            for _ in 0..200 {
                step(m, &sys, &mut o, f64::from(dt));
                step_ode(m, &mut x, &mut v, &mut xp, dt, &mut s, |x, _v, a| {
                    a[0] = -4.0 * x[0];
                });
            }
            assert!(
                (f64::from(x[0]) - o.x).abs() < 1e-4,
                "{m:?}: {} vs {}",
                x[0],
                o.x
            );
        }
    }
}
