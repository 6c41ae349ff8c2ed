// OpenCL C port of web/src/demos/integrators/sweep.wgsl, the oracle of the stability sweep.
//
// Thread i integrates one 1-D oscillator, starting from (x[i], v[i]), with its own time step
// dt[i] (s) for nsteps[i] steps, using the method P->method, in float; then it writes x[i],
// v[i] back.
//
// Same kernel name (sweep_step) and same argument order as the WGSL bindings:
//   0  P       __constant SweepParams*: a 32-byte buffer holding exactly the bytes of the WGSL
//              uniform (the host packs it like core-rs's #[repr(C)] SweepParams)
//   1  dt      __global const float*
//   2  nsteps  __global const uint*
//   3  x       __global float* (read and written)
//   4  v       __global float* (read and written)
// Launch with a global size that is a multiple of 64 (the WGSL workgroup size) covering n.

// OpenCL C may fuse a*b + c into one rounding by default; the WGSL on lavapipe, the Rust twin
// and numpy do not, so the oracle must not either, or agreement to rounding is lost.
#pragma OPENCL FP_CONTRACT OFF

typedef struct {
    uint n;          // number of oscillators (threads that do work)
    uint method;     // 0 explicit Euler, 1 symplectic Euler, 2 Verlet, 3 RK2 midpoint, 4 RK4
    uint system;     // 0 spring, 1 pendulum
    uint _pad;
    float k_over_m;  // spring stiffness over mass, k/m (1/s^2)
    float c_over_m;  // damping over mass, c/m (1/s), both systems
    float g_over_l;  // pendulum gravity over length, g/l (1/s^2)
    float _pad2;
} SweepParams;

// A run stops when |x| or |v| would exceed this: an unstable run then keeps its last state.
#define X_MAX 1e30f

// Position x (m, or rad for the pendulum) and velocity v (m/s, rad/s) of one oscillator.
typedef struct {
    float x;
    float v;
} State;

static State state(float x, float v) {
    State s;
    s.x = x;
    s.v = v;
    return s;
}

// Acceleration a(x, v) of the chosen system.
static float accel(__constant const SweepParams* P, float x, float v) {
    if (P->system == 1u) {
        // pendulum: a = -(g/l) sin x - (c/m) v
        return -P->g_over_l * sin(x) - P->c_over_m * v;
    }
    // spring: a = -(k/m) x - (c/m) v
    return -P->k_over_m * x - P->c_over_m * v;
}

// |s| <= X_MAX, false for inf and NaN (IEEE comparisons: this file is built without
// -cl-fast-relaxed-math, so no bit trick as in the WGSL is needed).
static bool bounded(float s) {
    return fabs(s) <= X_MAX;
}

// One step of size dt from state s with the method P->method.
static State step(__constant const SweepParams* P, State s, float dt) {
    const float x = s.x;
    const float v = s.v;
    const float h = 0.5f * dt;
    switch (P->method) {
        case 0u: {
            // explicit Euler: x' = x + v dt, v' = v + a(x, v) dt
            const float a = accel(P, x, v);
            return state(x + v * dt, v + a * dt);
        }
        case 1u: {
            // symplectic Euler: v' = v + a(x, v) dt, then x' = x + v' dt
            const float v1 = v + accel(P, x, v) * dt;
            return state(x + v1 * dt, v1);
        }
        case 2u: {
            // Verlet, velocity form. Its positions are those of Stormer's position Verlet
            // x' = 2x - x_prev + a dt^2 (same recurrence, up to rounding).
            // With damping, the final half kick uses a(x', v_half): explicit in v.
            const float v_half = v + h * accel(P, x, v);        // v_half = v + a(x, v) dt/2
            const float x1 = x + v_half * dt;                   // x' = x + v_half dt
            const float v1 = v_half + h * accel(P, x1, v_half); // v' = v_half + a(x', v_half) dt/2
            return state(x1, v1);
        }
        case 3u: {
            // RK2 midpoint: (x_m, v_m) = (x, v) + (v, a(x, v)) dt/2; (x', v') = (x, v) + (v_m, a(x_m, v_m)) dt
            const float x_mid = x + h * v;
            const float v_mid = v + h * accel(P, x, v);
            return state(x + dt * v_mid, v + dt * accel(P, x_mid, v_mid));
        }
        case 4u: {
            // RK4: k_j = f(y + c_j dt k_{j-1}) with f(x, v) = (v, a(x, v));
            // y' = y + dt/6 (k1 + 2 k2 + 2 k3 + k4)
            const float k1x = v;
            const float k1v = accel(P, x, v);
            const float k2x = v + h * k1v;
            const float k2v = accel(P, x + h * k1x, v + h * k1v);
            const float k3x = v + h * k2v;
            const float k3v = accel(P, x + h * k2x, v + h * k2v);
            const float k4x = v + dt * k3v;
            const float k4v = accel(P, x + dt * k3x, v + dt * k3v);
            const float sixth = dt / 6.0f;
            return state(x + sixth * (k1x + 2.0f * k2x + 2.0f * k3x + k4x),
                         v + sixth * (k1v + 2.0f * k2v + 2.0f * k3v + k4v));
        }
        default:
            // unknown method (the host rejects it): leave the state unchanged
            return s;
    }
}

__kernel void sweep_step(__constant const SweepParams* P,
                         __global const float* dt,
                         __global const uint* nsteps,
                         __global float* x,
                         __global float* v) {
    const uint i = get_global_id(0);
    if (i >= P->n) {
        return;
    }
    const float dt_i = dt[i];
    State s = state(x[i], v[i]);
    for (uint n = 0u; n < nsteps[i]; n++) {
        const State s1 = step(P, s, dt_i);
        // stop early: keep the last state whose |x| and |v| are at most X_MAX
        if (!bounded(s1.x) || !bounded(s1.v)) {
            break;
        }
        s = s1;
    }
    x[i] = s.x;
    v[i] = s.v;
}
