// OpenCL C port of web/src/demos/shallow_water/water.wgsl: the oracle of the shallow-water
// chapter (Saint-Venant on a staggered MAC grid, slides 35-49).
//
// Same kernel names and argument order as the WGSL bindings (each kernel takes the ordered
// subset of them that it uses):
//   0 P (__constant Params*, the 64 bytes of the WGSL uniform)   1 g    2 eta   3 v1   4 v2
//   5 eta2   6 v1b   7 v2b   8 stats (read only here: stats[4] is the auto time step)
// Layout: eta, g [j*nx + i]; v1 [j*(nx+1) + i] on x-faces; v2 [j*nx + i] on y-faces.
// Launch the grid kernels on a 2-D range covering (nx+1) x (ny+1) work items. A step is
// advect_<scheme>, height_<scheme>, velocity_<scheme> (the walls are set by velocity_*).
// See the WGSL file for the slide line each kernel implements; the expressions are the same,
// in the same order.

// The WGSL on lavapipe, numpy and the Rust side do not fuse a*b + c; the oracle must not either.
#pragma OPENCL FP_CONTRACT OFF

typedef struct {
    uint nx;           // cells along x
    uint ny;           // cells along y
    uint scheme;       // 0 course, 1 conservative
    uint auto_dt;      // 1: dt = stats[S_DT], 0: dt = P->dt
    float dx;          // cell size (m)
    float dt;          // time step (s); with auto_dt, the largest step allowed
    float a;           // gravity a (m/s^2)
    float damping;     // velocity damping (1/s)
    float cfl;         // Courant number C of the auto dt
    float level;       // water surface (m) that init fills to
    uint brush_mode;   // 0 water (eta), 1 terrain (g)
    uint _pad;
    float brush_x;     // brush centre x (m)
    float brush_y;     // brush centre y (m)
    float brush_r;     // brush radius (m)
    float brush_amount;// height (m) added at the brush centre
} Params;

#define S_DT 4
#define DRY 1e-4f

typedef __constant const Params* PP;
typedef __global float* F;

static float step_dt(PP P, __global const float* stats) {
    return P->auto_dt != 0u ? stats[S_DT] : P->dt;
}

// (1 - f) a + f b
static float lerp1(float a, float b, float f) {
    return (1.0f - f) * a + f * b;
}

// Lower sample index and fraction of coordinate u on samples 0..m-1 (clamped).
static float2 cell_of(float u, uint m) {
    const float uc = clamp(u, 0.0f, (float)(m - 1u));
    const float i0 = fmin(floor(uc), (float)(m - 2u));
    return (float2)(i0, uc - i0);
}

// Bilinear sample of array q with row width w and rows of height hgt at sample coords (u, v).
static float sample_q(__global const float* q, uint w, uint hgt, float u, float v) {
    const float2 cx = cell_of(u, w);
    const float2 cy = cell_of(v, hgt);
    const uint k = (uint)cy.x * w + (uint)cx.x;
    const float bottom = lerp1(q[k], q[k + 1u], cx.y);
    const float top = lerp1(q[k + w], q[k + w + 1u], cx.y);
    return lerp1(bottom, top, cy.y);
}

static float sample_eta(PP P, __global const float* eta, float2 p) {
    return sample_q(eta, P->nx, P->ny, p.x - 0.5f, p.y - 0.5f);
}
static float sample_v1(PP P, __global const float* v1, float2 p) {
    return sample_q(v1, P->nx + 1u, P->ny, p.x, p.y - 0.5f);
}
static float sample_v2(PP P, __global const float* v2, float2 p) {
    return sample_q(v2, P->nx, P->ny + 1u, p.x - 0.5f, p.y);
}

// Advected x velocity of x-face (i, j): v1 at p - s v(p), p the face centre (v1 there is the
// face's own value, v2 the bilinear mean of its four neighbours).
static float advect_v1(PP P, __global const float* v1, __global const float* v2, uint i, uint j, float s) {
    const float2 p = (float2)((float)i, (float)j + 0.5f);
    const float u = v1[j * (P->nx + 1u) + i];
    return sample_v1(P, v1, (float2)(p.x - s * u, p.y - s * sample_v2(P, v2, p)));
}

// Advected y velocity of y-face (i, j), as advect_v1.
static float advect_v2(PP P, __global const float* v1, __global const float* v2, uint i, uint j, float s) {
    const float2 p = (float2)((float)i + 0.5f, (float)j);
    const float u = v2[j * P->nx + i];
    return sample_v2(P, v2, (float2)(p.x - s * sample_v1(P, v1, p), p.y - s * u));
}

// init: still water up to P->level, eta = max(level - g, 0), v = 0.
__kernel void init(PP P, F g, F eta, F v1, F v2) {
    const uint i = get_global_id(0), j = get_global_id(1);
    if (i < P->nx && j < P->ny) {
        const uint c = j * P->nx + i;
        eta[c] = fmax(P->level - g[c], 0.0f);
    }
    if (i <= P->nx && j < P->ny) v1[j * (P->nx + 1u) + i] = 0.0f;
    if (i < P->nx && j <= P->ny) v2[j * P->nx + i] = 0.0f;
}

// advect_course - slide "advect(eta), advect(v1), advect(v2)": q_b(x) = q(x - dt v(x)),
// bilinear, all three fields in one pass.
__kernel void advect_course(PP P, F eta, F v1, F v2, F eta2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    const float s = step_dt(P, stats) / P->dx;
    if (i <= P->nx && j < P->ny) v1b[j * (P->nx + 1u) + i] = advect_v1(P, v1, v2, i, j, s);
    if (i < P->nx && j <= P->ny) v2b[j * P->nx + i] = advect_v2(P, v1, v2, i, j, s);
    if (i < P->nx && j < P->ny) {
        const uint f = j * (P->nx + 1u) + i;
        const float u = lerp1(v1[f], v1[f + 1u], 0.5f);
        const uint c = j * P->nx + i;
        const float v = lerp1(v2[c], v2[c + P->nx], 0.5f);
        eta2[c] = sample_eta(P, eta, (float2)((float)i + 0.5f - s * u, (float)j + 0.5f - s * v));
    }
}

// advect_conservative - advects v only and copies eta (its fluxes move the water).
__kernel void advect_conservative(PP P, F eta, F v1, F v2, F eta2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    const float s = step_dt(P, stats) / P->dx;
    if (i <= P->nx && j < P->ny) v1b[j * (P->nx + 1u) + i] = advect_v1(P, v1, v2, i, j, s);
    if (i < P->nx && j <= P->ny) v2b[j * P->nx + i] = advect_v2(P, v1, v2, i, j, s);
    if (i < P->nx && j < P->ny) {
        const uint c = j * P->nx + i;
        eta2[c] = eta[c];
    }
}

// Outflow limiter of cell (i, j): 1 / max(1, dt/dx * sum of outgoing speeds).
static float outflow_limit(PP P, __global const float* v1b, __global const float* v2b, uint i, uint j, float s) {
    const uint w = P->nx + 1u;
    const float out_speed = fmax(v1b[j * w + i + 1u], 0.0f) + fmax(-v1b[j * w + i], 0.0f)
        + fmax(v2b[(j + 1u) * P->nx + i], 0.0f) + fmax(-v2b[j * P->nx + i], 0.0f);
    const float o = s * out_speed;
    return o > 1.0f ? 1.0f / o : 1.0f;
}

// Upwinded flux through x-face (i, j), 0 on the walls.
static float flux_x(PP P, __global const float* eta2, __global const float* v1b, __global const float* v2b, uint i, uint j, float s) {
    if (i == 0u || i >= P->nx) return 0.0f;
    const float u = v1b[j * (P->nx + 1u) + i];
    const uint up = u > 0.0f ? i - 1u : i;
    return u * eta2[j * P->nx + up] * outflow_limit(P, v1b, v2b, up, j, s);
}

// Upwinded flux through y-face (i, j), 0 on the walls.
static float flux_y(PP P, __global const float* eta2, __global const float* v1b, __global const float* v2b, uint i, uint j, float s) {
    if (j == 0u || j >= P->ny) return 0.0f;
    const float u = v2b[j * P->nx + i];
    const uint up = u > 0.0f ? j - 1u : j;
    return u * eta2[up * P->nx + i] * outflow_limit(P, v1b, v2b, i, up, s);
}

// height_course - slide "eta <- eta - eta div(v) dt".
__kernel void height_course(PP P, F eta, F eta2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    if (i >= P->nx || j >= P->ny) return;
    const float dt = step_dt(P, stats);
    const uint c = j * P->nx + i;
    const uint w = P->nx + 1u;
    const float div = ((v1b[j * w + i + 1u] - v1b[j * w + i]) + (v2b[(j + 1u) * P->nx + i] - v2b[j * P->nx + i])) / P->dx;
    eta[c] = eta2[c] - eta2[c] * div * dt;
}

// height_conservative - upwinded fluxes, eta >= 0.
__kernel void height_conservative(PP P, F eta, F eta2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    if (i >= P->nx || j >= P->ny) return;
    const float s = step_dt(P, stats) / P->dx;
    const uint c = j * P->nx + i;
    const float net = (flux_x(P, eta2, v1b, v2b, i + 1u, j, s) - flux_x(P, eta2, v1b, v2b, i, j, s))
        + (flux_y(P, eta2, v1b, v2b, i, j + 1u, s) - flux_y(P, eta2, v1b, v2b, i, j, s));
    eta[c] = fmax(eta2[c] - s * net, 0.0f);
}

// Face velocity between cells l and r: slide "v <- v - dt a (h_r - h_l)/dx", damping.
static float face_velocity(PP P, __global const float* g, __global const float* eta, float vb, uint l, uint r, float dt) {
    const float hl = eta[l] + g[l];
    const float hr = eta[r] + g[r];
    const float v = vb - dt * P->a * (hr - hl) / P->dx;
    return v * fmax(0.0f, 1.0f - P->damping * dt);
}

// face_velocity with the wet/dry rules: a dry higher cell exerts no force, nothing flows.
static float face_velocity_wet_dry(PP P, __global const float* g, __global const float* eta, float vb, uint l, uint r, float dt) {
    const uint upper = eta[l] + g[l] > eta[r] + g[r] ? l : r;
    if (eta[upper] <= DRY) return 0.0f;
    return face_velocity(P, g, eta, vb, l, r, dt);
}

// velocity_course - slide "v1 += -dt a dh/dx, v2 += -dt a dh/dy" on the interior faces;
// slide "boundary": reflecting walls, v.n = 0.
__kernel void velocity_course(PP P, F g, F eta, F v1, F v2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    const float dt = step_dt(P, stats);
    if (i <= P->nx && j < P->ny) {
        const uint f = j * (P->nx + 1u) + i;
        v1[f] = (i > 0u && i < P->nx) ? face_velocity(P, g, eta, v1b[f], j * P->nx + i - 1u, j * P->nx + i, dt) : 0.0f;
    }
    if (i < P->nx && j <= P->ny) {
        const uint f = j * P->nx + i;
        v2[f] = (j > 0u && j < P->ny) ? face_velocity(P, g, eta, v2b[f], (j - 1u) * P->nx + i, j * P->nx + i, dt) : 0.0f;
    }
}

// velocity_conservative - velocity_course with the wet/dry rules.
__kernel void velocity_conservative(PP P, F g, F eta, F v1, F v2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    const float dt = step_dt(P, stats);
    if (i <= P->nx && j < P->ny) {
        const uint f = j * (P->nx + 1u) + i;
        v1[f] = (i > 0u && i < P->nx) ? face_velocity_wet_dry(P, g, eta, v1b[f], j * P->nx + i - 1u, j * P->nx + i, dt) : 0.0f;
    }
    if (i < P->nx && j <= P->ny) {
        const uint f = j * P->nx + i;
        v2[f] = (j > 0u && j < P->ny) ? face_velocity_wet_dry(P, g, eta, v2b[f], (j - 1u) * P->nx + i, j * P->nx + i, dt) : 0.0f;
    }
}

// brush: adds amount * max(0, 1 - d^2/r^2) to eta (mode 0, eta >= 0) or g (mode 1).
__kernel void brush(PP P, F g, F eta) {
    const uint i = get_global_id(0), j = get_global_id(1);
    if (i >= P->nx || j >= P->ny) return;
    const float dxc = ((float)i + 0.5f) * P->dx - P->brush_x;
    const float dyc = ((float)j + 0.5f) * P->dx - P->brush_y;
    const float q = (dxc * dxc + dyc * dyc) / (P->brush_r * P->brush_r);
    const float w = fmax(0.0f, 1.0f - q);
    if (w <= 0.0f) return;
    const uint c = j * P->nx + i;
    if (P->brush_mode == 0u) {
        eta[c] = fmax(eta[c] + P->brush_amount * w, 0.0f);
    } else {
        g[c] = g[c] + P->brush_amount * w;
    }
}
