//! CPU twin of the stability-sweep kernel `web/src/demos/integrators/sweep.wgsl`.
//!
//! Same names, same structure and the same f32 expressions in the same order as the shader,
//! so the two can be read side by side and agree to rounding. Plain Rust (no wgpu): it builds
//! for wasm32 too. The GPU runner is `crate::common::gpu` (native only).

/// Method codes of [`SweepParams::method`].
pub mod method {
    /// Explicit (forward) Euler.
    pub const EXPLICIT_EULER: u32 = 0;
    /// Symplectic (semi-implicit) Euler: velocity first.
    pub const SYMPLECTIC_EULER: u32 = 1;
    /// Velocity Verlet (same positions as Störmer position Verlet).
    pub const VERLET: u32 = 2;
    /// Second-order Runge–Kutta, midpoint rule.
    pub const RK2_MIDPOINT: u32 = 3;
    /// Classical fourth-order Runge–Kutta.
    pub const RK4: u32 = 4;
    /// Number of methods; valid codes are `0..COUNT`.
    pub const COUNT: u32 = 5;
    /// Names indexed by code, as the validation CLI and the tests print them.
    pub const NAMES: [&str; COUNT as usize] = [
        "explicit_euler",
        "symplectic_euler",
        "verlet",
        "rk2_midpoint",
        "rk4",
    ];
}

/// System codes of [`SweepParams::system`].
pub mod system {
    /// Damped spring: a = −(k/m) x − (c/m) v.
    pub const SPRING: u32 = 0;
    /// Damped pendulum: a = −(g/l) sin x − (c/m) v.
    pub const PENDULUM: u32 = 1;
    /// Number of systems; valid codes are `0..COUNT`.
    pub const COUNT: u32 = 2;
    /// Names indexed by code.
    pub const NAMES: [&str; COUNT as usize] = ["spring", "pendulum"];
}

/// A run stops when |x| or |v| would exceed this (same constant as `X_MAX` in the shader).
pub const X_MAX: f32 = 1e30;

/// Most steps one oscillator may take (a longer GPU thread could trip a driver watchdog).
pub const MAX_STEPS: u32 = 10_000_000;

/// Parameters of a sweep, laid out exactly like the WGSL uniform `SweepParams` (32 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(not(target_arch = "wasm32"), derive(bytemuck::Pod, bytemuck::Zeroable))]
pub struct SweepParams {
    /// Number of oscillators; every array of the sweep has this length.
    pub n: u32,
    /// Integration method, one of [`method`].
    pub method: u32,
    /// Physical system, one of [`system`].
    pub system: u32,
    /// Padding (write 0).
    pub _pad: u32,
    /// Spring stiffness over mass, k/m (1/s²).
    pub k_over_m: f32,
    /// Damping coefficient over mass, c/m (1/s), used by both systems.
    pub c_over_m: f32,
    /// Pendulum gravity over length, g/l (1/s²).
    pub g_over_l: f32,
    /// Padding (write 0).
    pub _pad2: f32,
}

impl SweepParams {
    /// Parameters for `n` oscillators; the padding is zeroed.
    pub fn new(
        n: u32,
        method: u32,
        system: u32,
        k_over_m: f32,
        c_over_m: f32,
        g_over_l: f32,
    ) -> Self {
        SweepParams {
            n,
            method,
            system,
            _pad: 0,
            k_over_m,
            c_over_m,
            g_over_l,
            _pad2: 0.0,
        }
    }

    /// Angular frequency ω of the undamped small oscillation (rad/s): √(k/m) or √(g/l),
    /// computed in f64 from the f32 coefficient that the kernel sees.
    pub fn omega(&self) -> f64 {
        let c = if self.system == system::PENDULUM {
            self.g_over_l
        } else {
            self.k_over_m
        };
        (c as f64).sqrt()
    }
}

/// Checks a sweep's parameters and arrays, as both the CPU twin and the GPU runner need them:
/// equal lengths `p.n`, known method and system, finite coefficients, finite dt > 0,
/// nsteps ≤ [`MAX_STEPS`], finite initial states.
pub fn check_sweep(
    p: &SweepParams,
    dt: &[f32],
    nsteps: &[u32],
    x: &[f32],
    v: &[f32],
) -> Result<(), String> {
    let n = p.n as usize;
    for (name, len) in [
        ("dt", dt.len()),
        ("nsteps", nsteps.len()),
        ("x", x.len()),
        ("v", v.len()),
    ] {
        if len != n {
            return Err(format!("sweep: {name} has {len} entries, but n = {n}"));
        }
    }
    if p.method >= method::COUNT {
        return Err(format!(
            "sweep: unknown method {} (0..{} = {:?})",
            p.method,
            method::COUNT,
            method::NAMES
        ));
    }
    if p.system >= system::COUNT {
        return Err(format!(
            "sweep: unknown system {} (0..{} = {:?})",
            p.system,
            system::COUNT,
            system::NAMES
        ));
    }
    for (name, c) in [
        ("k_over_m", p.k_over_m),
        ("c_over_m", p.c_over_m),
        ("g_over_l", p.g_over_l),
    ] {
        if !c.is_finite() {
            return Err(format!("sweep: {name} = {c} is not finite"));
        }
    }
    if let Some(i) = dt.iter().position(|&h| !(h.is_finite() && h > 0.0)) {
        return Err(format!("sweep: dt[{i}] = {} must be finite and > 0", dt[i]));
    }
    if let Some(i) = nsteps.iter().position(|&s| s > MAX_STEPS) {
        return Err(format!(
            "sweep: nsteps[{i}] = {} exceeds {MAX_STEPS}",
            nsteps[i]
        ));
    }
    if let Some(i) = (0..n).find(|&i| !(x[i].is_finite() && v[i].is_finite())) {
        return Err(format!(
            "sweep: initial state {i} = ({}, {}) is not finite",
            x[i], v[i]
        ));
    }
    Ok(())
}

/// Position x (m, or rad for the pendulum) and velocity v (m/s, rad/s) of one oscillator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Position (m, or rad).
    pub x: f32,
    /// Velocity (m/s, or rad/s).
    pub v: f32,
}

/// Acceleration a(x, v) of the chosen system (m/s², or rad/s²).
fn accel(p: &SweepParams, x: f32, v: f32) -> f32 {
    if p.system == system::PENDULUM {
        // pendulum: a = −(g/l) sin x − (c/m) v
        return -p.g_over_l * libm::sinf(x) - p.c_over_m * v;
    }
    // spring: a = −(k/m) x − (c/m) v
    -p.k_over_m * x - p.c_over_m * v
}

/// |s| ≤ X_MAX, false for inf and NaN (Rust keeps IEEE comparisons, so no bit trick is needed).
fn bounded(s: f32) -> bool {
    s.abs() <= X_MAX
}

/// One step of size dt (s) from state s with the method `p.method`.
pub fn step(p: &SweepParams, s: State, dt: f32) -> State {
    let State { x, v } = s;
    let h = 0.5 * dt;
    match p.method {
        method::EXPLICIT_EULER => {
            // explicit Euler: x' = x + v dt, v' = v + a(x, v) dt
            let a = accel(p, x, v);
            State {
                x: x + v * dt,
                v: v + a * dt,
            }
        }
        method::SYMPLECTIC_EULER => {
            // symplectic Euler: v' = v + a(x, v) dt, then x' = x + v' dt
            let v1 = v + accel(p, x, v) * dt;
            State {
                x: x + v1 * dt,
                v: v1,
            }
        }
        method::VERLET => {
            // Verlet, velocity form. Its positions are those of Störmer's position Verlet
            // x' = 2x − x_prev + a dt² (same recurrence, up to rounding).
            // With damping, the final half kick uses a(x', v_half): explicit in v.
            let v_half = v + h * accel(p, x, v); // v½ = v + a(x, v) dt/2
            let x1 = x + v_half * dt; // x' = x + v½ dt
            let v1 = v_half + h * accel(p, x1, v_half); // v' = v½ + a(x', v½) dt/2
            State { x: x1, v: v1 }
        }
        method::RK2_MIDPOINT => {
            // RK2 midpoint: (x_m, v_m) = (x, v) + (v, a(x, v)) dt/2; (x', v') = (x, v) + (v_m, a(x_m, v_m)) dt
            let x_mid = x + h * v;
            let v_mid = v + h * accel(p, x, v);
            State {
                x: x + dt * v_mid,
                v: v + dt * accel(p, x_mid, v_mid),
            }
        }
        method::RK4 => {
            // RK4: k_j = f(y + c_j dt k_{j−1}) with f(x, v) = (v, a(x, v));
            // y' = y + dt/6 (k1 + 2 k2 + 2 k3 + k4)
            let k1x = v;
            let k1v = accel(p, x, v);
            let k2x = v + h * k1v;
            let k2v = accel(p, x + h * k1x, v + h * k1v);
            let k3x = v + h * k2v;
            let k3v = accel(p, x + h * k2x, v + h * k2v);
            let k4x = v + dt * k3v;
            let k4v = accel(p, x + dt * k3x, v + dt * k3v);
            let sixth = dt / 6.0;
            State {
                x: x + sixth * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
                v: v + sixth * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
            }
        }
        // unknown method (check_sweep rejects it): leave the state unchanged
        _ => s,
    }
}

/// Integrates oscillator i from (`x[i]`, `v[i]`) with step `dt[i]` (s) for `nsteps[i]` steps, in place,
/// exactly like thread i of `sweep_step`: a run stops early, keeping its last state with
/// |x|, |v| ≤ [`X_MAX`], when the next one would be larger or not finite.
pub fn sweep_cpu(
    p: &SweepParams,
    dt: &[f32],
    nsteps: &[u32],
    x: &mut [f32],
    v: &mut [f32],
) -> Result<(), String> {
    check_sweep(p, dt, nsteps, x, v)?;
    for i in 0..p.n as usize {
        let dt_i = dt[i];
        let mut s = State { x: x[i], v: v[i] };
        for _ in 0..nsteps[i] {
            let s1 = step(p, s, dt_i);
            // stop early: keep the last state whose |x| and |v| are at most X_MAX
            if !bounded(s1.x) || !bounded(s1.v) {
                break;
            }
            s = s1;
        }
        x[i] = s.x;
        v[i] = s.v;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spring(method: u32) -> SweepParams {
        SweepParams::new(1, method, system::SPRING, 4.0, 0.0, 0.0)
    }

    #[test]
    fn explicit_euler_energy_grows_by_one_plus_omega_dt_squared_each_step() {
        // E' = E (1 + ω² dt²) for the undamped spring, E = (v² + ω² x²)/2
        let p = spring(method::EXPLICIT_EULER);
        let (dt, n) = (0.01_f32, 1000_u32);
        let (mut x, mut v) = ([1.0_f32], [0.0_f32]);
        sweep_cpu(&p, &[dt], &[n], &mut x, &mut v).unwrap();
        let energy = |x: f32, v: f32| 0.5 * (v as f64).powi(2) + 0.5 * 4.0 * (x as f64).powi(2);
        let expected = energy(1.0, 0.0) * (1.0 + 4.0 * (dt as f64).powi(2)).powi(n as i32);
        let got = energy(x[0], v[0]);
        assert!(
            (got - expected).abs() <= 1e-4 * expected,
            "E = {got}, expected {expected}"
        );
    }

    #[test]
    fn unstable_run_keeps_its_last_bounded_state() {
        // symplectic Euler is unstable for ω dt > 2: here ω dt = 3
        let p = spring(method::SYMPLECTIC_EULER);
        let (mut x, mut v) = ([1.0_f32], [0.0_f32]);
        sweep_cpu(&p, &[1.5], &[100_000], &mut x, &mut v).unwrap();
        assert!(x[0].abs() <= X_MAX && v[0].abs() <= X_MAX);
        assert!(
            x[0].abs().max(v[0].abs()) > 1e27,
            "stopped too early: ({}, {})",
            x[0],
            v[0]
        );
    }

    #[test]
    fn bad_input_is_an_error() {
        let p = spring(method::RK4);
        let (mut x, mut v) = ([1.0_f32], [0.0_f32]);
        assert!(sweep_cpu(&p, &[0.0], &[1], &mut x, &mut v).is_err());
        assert!(sweep_cpu(&p, &[f32::NAN], &[1], &mut x, &mut v).is_err());
        assert!(sweep_cpu(&p, &[0.1, 0.1], &[1, 1], &mut x, &mut v).is_err());
        assert!(sweep_cpu(&spring(7), &[0.1], &[1], &mut x, &mut v).is_err());
        let mut bad = p;
        bad.system = 2;
        assert!(sweep_cpu(&bad, &[0.1], &[1], &mut x, &mut v).is_err());
    }
}
