// Stability sweep for the integrators chapter.
//
// Thread i integrates one 1-D oscillator, starting from (x[i], v[i]), with its own time step
// dt[i] (s) for nsteps[i] steps, using the method P.method, in f32; then it writes x[i], v[i]
// back. The browser, the native runner (core-rs/src/integrators/gpu.rs) and the OpenCL port
// (kernels-cl/integrators/sweep.cl) all use these bindings, in this order.
//
// The CPU twin is core-rs/src/integrators/sweep.rs; the numpy reference is validation/integrators/sweep.py. All
// of them evaluate the same expressions in the same order, so that they agree to rounding.

struct SweepParams {
    n: u32,          // number of oscillators (threads that do work)
    method: u32,     // 0 explicit Euler, 1 symplectic Euler, 2 Verlet, 3 RK2 midpoint, 4 RK4
    system: u32,     // 0 spring, 1 pendulum
    _pad: u32,
    k_over_m: f32,   // spring stiffness over mass, k/m (1/s²)
    c_over_m: f32,   // damping over mass, c/m (1/s), both systems
    g_over_l: f32,   // pendulum gravity over length, g/l (1/s²)
    _pad2: f32,
}

@group(0) @binding(0) var<uniform> P: SweepParams;
@group(0) @binding(1) var<storage, read> dt: array<f32>;
@group(0) @binding(2) var<storage, read> nsteps: array<u32>;
@group(0) @binding(3) var<storage, read_write> x: array<f32>;
@group(0) @binding(4) var<storage, read_write> v: array<f32>;

/// A run stops when |x| or |v| would exceed this: an unstable run then keeps its last state.
const X_MAX: f32 = 1e30;

/// Position x (m, or rad for the pendulum) and velocity v (m/s, rad/s) of one oscillator.
struct State {
    x: f32,
    v: f32,
}

/// Acceleration a(x, v) of the chosen system.
fn accel(x: f32, v: f32) -> f32 {
    if (P.system == 1u) {
        // pendulum: a = −(g/l) sin x − (c/m) v
        return -P.g_over_l * sin(x) - P.c_over_m * v;
    }
    // spring: a = −(k/m) x − (c/m) v
    return -P.k_over_m * x - P.c_over_m * v;
}

/// |s| ≤ X_MAX, false for inf and NaN. WGSL lets the compiler assume that no inf or NaN exists,
/// so `abs(s) <= X_MAX` might be folded to true for them. Comparing the bit patterns cannot be:
/// for non-negative floats the order of the bits is the order of the values, and inf and NaN
/// lie above every finite float.
fn bounded(s: f32) -> bool {
    return (bitcast<u32>(s) & 0x7fffffffu) <= bitcast<u32>(X_MAX);
}

/// One step of size dt from state s with the method P.method.
fn step(s: State, dt: f32) -> State {
    let x = s.x;
    let v = s.v;
    let h = 0.5 * dt;
    switch P.method {
        case 0u: {
            // explicit Euler: x' = x + v dt, v' = v + a(x, v) dt
            let a = accel(x, v);
            return State(x + v * dt, v + a * dt);
        }
        case 1u: {
            // symplectic Euler: v' = v + a(x, v) dt, then x' = x + v' dt
            let v1 = v + accel(x, v) * dt;
            return State(x + v1 * dt, v1);
        }
        case 2u: {
            // Verlet, velocity form. Its positions are those of Störmer's position Verlet
            // x' = 2x − x_prev + a dt² (same recurrence, up to rounding).
            // With damping, the final half kick uses a(x', v_half): explicit in v.
            let v_half = v + h * accel(x, v);    // v½ = v + a(x, v) dt/2
            let x1 = x + v_half * dt;            // x' = x + v½ dt
            let v1 = v_half + h * accel(x1, v_half); // v' = v½ + a(x', v½) dt/2
            return State(x1, v1);
        }
        case 3u: {
            // RK2 midpoint: (x_m, v_m) = (x, v) + (v, a(x, v)) dt/2; (x', v') = (x, v) + (v_m, a(x_m, v_m)) dt
            let x_mid = x + h * v;
            let v_mid = v + h * accel(x, v);
            return State(x + dt * v_mid, v + dt * accel(x_mid, v_mid));
        }
        case 4u: {
            // RK4: k_j = f(y + c_j dt k_{j−1}) with f(x, v) = (v, a(x, v));
            // y' = y + dt/6 (k1 + 2 k2 + 2 k3 + k4)
            let k1x = v;
            let k1v = accel(x, v);
            let k2x = v + h * k1v;
            let k2v = accel(x + h * k1x, v + h * k1v);
            let k3x = v + h * k2v;
            let k3v = accel(x + h * k2x, v + h * k2v);
            let k4x = v + dt * k3v;
            let k4v = accel(x + dt * k3x, v + dt * k3v);
            let sixth = dt / 6.0;
            return State(
                x + sixth * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
                v + sixth * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
            );
        }
        default: {
            // unknown method (the host rejects it): leave the state unchanged
            return s;
        }
    }
}

@compute @workgroup_size(64)
fn sweep_step(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.n) {
        return;
    }
    let dt_i = dt[i];
    var s = State(x[i], v[i]);
    for (var n = 0u; n < nsteps[i]; n++) {
        let s1 = step(s, dt_i);
        // stop early: keep the last state whose |x| and |v| are at most X_MAX
        if (!bounded(s1.x) || !bounded(s1.v)) {
            break;
        }
        s = s1;
    }
    x[i] = s.x;
    v[i] = s.v;
}
