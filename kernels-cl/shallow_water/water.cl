// OpenCL C port of web/src/demos/shallow_water/water.wgsl: the oracle of the shallow-water
// chapter (Saint-Venant on a staggered MAC grid, slides 35-49).
//
// Same kernel names and argument order as the WGSL bindings (each kernel takes the ordered
// subset of them that it uses):
//   0 P (__constant Params*, the 64 bytes of the WGSL uniform)   1 g    2 eta   3 v1   4 v2
//   5 eta2   6 v1b   7 v2b   8 stats (read only here: stats[4] is the auto time step)
// Layout: eta, g [j*nx + i]; v1 [j*(nx+1) + i] on x-faces; v2 [j*nx + i] on y-faces.
// Launch the grid kernels on a 2-D range covering (nx+1) x (ny+1) work items, the strip kernels
// (see ROWS) on (nx+1) x ceil((ny+1)/ROWS). A step is
// advect_<scheme>, height_<scheme>, velocity_<scheme> (the walls are set by velocity_*); for the slides
// scheme advect_slides, height_velocity_slides (the last two fused).
// See the WGSL file for the slide line each kernel implements; the expressions are the same,
// in the same order. Params, the kernels' arguments (the bindings' names), ROWS and S_DT are
// declared in web/src/demos/shallow_water/kernels.json, which the host (water.py) reads and
// validation/common/test_kernel_ports.py compares with this file.

// The WGSL on lavapipe, numpy and the Rust side do not fuse a*b + c; the oracle must not either.
#pragma OPENCL FP_CONTRACT OFF

typedef struct {
    uint nx;           // cells along x
    uint ny;           // cells along y
    uint scheme;       // 0 slides, 1 volume, 2 momentum
    uint auto_dt;      // 1: dt = stats[S_DT], 0: dt = P->dt
    float dx;          // cell size (m)
    float dt;          // time step (s); with auto_dt, the largest step allowed
    float a;           // gravity a (m/s^2)
    float damping;     // velocity damping (1/s)
    float cfl;         // Courant number C of the auto dt
    float level;       // water surface (m) that init fills to
    uint brush_mode;   // 0 water (eta), 1 terrain (g)
    uint boundary;     // 0 "walls" (reflecting), 1 "open" (absorbing: see open_face)
    float brush_x;     // brush centre x (m)
    float brush_y;     // brush centre y (m)
    float brush_r;     // brush radius (m)
    float brush_amount;// height (m) added at the brush centre
} Params;

#define S_DT 4
#define DRY 1e-4f
// Rows per work item of the strip kernels (height_velocity_slides, height_volume,
// velocity_volume): work item (i, t) handles rows j = ROWS*t .. ROWS*t + ROWS - 1 (ROWS of
// the WGSL; launch them on (nx+1) x ceil((ny+1)/ROWS) work items, the others on (nx+1) x (ny+1)).
#define ROWS 4u

// The builtins used here, written so that they inline. PoCL 3.0 (the oracle's OpenCL) leaves
// each call of its library's min, max, fmin, fmax, clamp, floor and sqrt a real function call
// (its remarks: "not inlined ... conflicting attributes"), dozens per work item in
// advect_slides, and LLVM does not unroll or vectorise PoCL's loop over the work items around a
// call. The clang builtins below are the same operations (llvm.minnum, llvm.floor,
// llvm.sqrt: IEEE-exact, as the library's), so the results are bit for bit the same, and the
// slides step is 2.2-2.6x as fast on PoCL (docs/benchmarks.md "shallow_water").
static inline uint min_u(uint a, uint b) { return a < b ? a : b; }
static inline uint max_u(uint a, uint b) { return a > b ? a : b; }
static inline float fmin_f(float a, float b) { return __builtin_fminf(a, b); }
static inline float fmax_f(float a, float b) { return __builtin_fmaxf(a, b); }
static inline float floor_f(float x) { return __builtin_floorf(x); }
static inline float sqrt_f(float x) { return __builtin_sqrtf(x); }

typedef __constant const Params* PP;
typedef __global float* F;

static float step_dt(PP P, __global const float* stats) {
    return P->auto_dt != 0u ? stats[S_DT] : P->dt;
}

// The last kernel of a step: work item (0, 0) adds the step's dt to the simulated time
// stats[S_TIME] (add_time of the WGSL).
#define S_TIME 7
static void add_time(PP P, F stats) {
    if (get_global_id(0) == 0 && get_global_id(1) == 0) stats[S_TIME] = stats[S_TIME] + step_dt(P, stats);
}

// (1 - f) a + f b
static float lerp1(float a, float b, float f) {
    return (1.0f - f) * a + f * b;
}

// The grid sizes as floats for cell_of: nx0 = nx, nx1 = nx - 1, nx2 = nx - 2, ny likewise
// (dims() of the WGSL).
typedef struct { float nx0, nx1, nx2, ny0, ny1, ny2; } Dims;

static Dims dims(PP P) {
    const float nx = (float)(int)P->nx, ny = (float)(int)P->ny;
    const Dims d = {nx, nx - 1.0f, nx - 2.0f, ny, ny - 1.0f, ny - 2.0f};
    return d;
}

// Lower sample index and fraction of coordinate u on samples 0..m-1 (clamped), hi = m - 1,
// lo = m - 2.
static float2 cell_of(float u, float hi, float lo) {
    const float uc = fmin_f(fmax_f(u, 0.0f), hi);
    const float i0 = fmin_f(floor_f(uc), lo);
    return (float2)(i0, uc - i0);
}

// Bilinear sample of array q with row width w at sample coords (u, v), clamped
// (cell_of bounds hx, lx along x and hy, ly along y).
static float sample_q(__global const float* q, uint w, float u, float v, float hx, float lx, float hy, float ly) {
    const float2 cx = cell_of(u, hx, lx);
    const float2 cy = cell_of(v, hy, ly);
    const uint k = (uint)((int)cy.x * (int)w + (int)cx.x);
    const float bottom = lerp1(q[k], q[k + 1u], cx.y);
    const float top = lerp1(q[k + w], q[k + w + 1u], cx.y);
    return lerp1(bottom, top, cy.y);
}

static float sample_eta(PP P, __global const float* eta, float2 p, Dims d) {
    return sample_q(eta, P->nx, p.x - 0.5f, p.y - 0.5f, d.nx1, d.nx2, d.ny1, d.ny2);
}
static float sample_v1(PP P, __global const float* v1, float2 p, Dims d) {
    return sample_q(v1, P->nx + 1u, p.x, p.y - 0.5f, d.nx0, d.nx1, d.ny1, d.ny2);
}
static float sample_v2(PP P, __global const float* v2, float2 p, Dims d) {
    return sample_q(v2, P->nx, p.x - 0.5f, p.y, d.nx1, d.nx2, d.ny0, d.ny1);
}

// The 8 face velocities around work item (i, j) that the advection reads at the face and cell
// centres, indices clamped into the arrays (see Stencil in the WGSL):
//   v1 at columns i, i1 = min(i+1, nx) on rows jl = max(j,1)-1, jr = min(j, ny-1);
//   v2 at columns il = max(i,1)-1, ir = min(i, nx-1) on rows j, j1 = min(j+1, ny).
typedef struct {
    float a_l0, a_l1, a_r0, a_r1; // v1(i, jl), v1(i1, jl), v1(i, jr), v1(i1, jr)
    float b_0l, b_0r, b_1l, b_1r; // v2(il, j), v2(ir, j), v2(il, j1), v2(ir, j1)
} Stencil;

static Stencil stencil(PP P, __global const float* v1, __global const float* v2, uint i, uint j) {
    const uint nx = P->nx, ny = P->ny, w = nx + 1u;
    const uint ic = min_u(i, nx), jc = min_u(j, ny);
    const uint i1 = min_u(ic + 1u, nx), jl = max_u(jc, 1u) - 1u, jr = min_u(jc, ny - 1u);
    const uint il = max_u(ic, 1u) - 1u, ir = min_u(ic, nx - 1u), j1 = min_u(jc + 1u, ny);
    const Stencil q = {v1[jl * w + ic], v1[jl * w + i1], v1[jr * w + ic], v1[jr * w + i1],
                       v2[jc * nx + il], v2[jc * nx + ir], v2[j1 * nx + il], v2[j1 * nx + ir]};
    return q;
}

// Fraction of cell_of at the centre of face k of m cells: 0 at k = 0, 1 at k = m, 1/2 between.
static float wall_frac(uint k, uint m) {
    return k == 0u ? 0.0f : (k >= m ? 1.0f : 0.5f);
}

// Advected x velocity of x-face (i, j): v1 at p - s v(p), p the face centre (v1 there is the
// face's own value, v2 the bilinear mean of its four neighbours).
static float advect_v1(PP P, __global const float* v1, Stencil q, uint i, uint j, float s, Dims d) {
    const float fx = wall_frac(i, P->nx);
    const float vv = lerp1(lerp1(q.b_0l, q.b_0r, fx), lerp1(q.b_1l, q.b_1r, fx), 0.5f);
    return sample_v1(P, v1, (float2)((float)(int)i - s * q.a_r0, (float)(int)j + 0.5f - s * vv), d);
}

// Advected y velocity of y-face (i, j), as advect_v1.
static float advect_v2(PP P, __global const float* v2, Stencil q, uint i, uint j, float s, Dims d) {
    const float fy = wall_frac(j, P->ny);
    const float uu = lerp1(lerp1(q.a_l0, q.a_l1, 0.5f), lerp1(q.a_r0, q.a_r1, 0.5f), fy);
    return sample_v2(P, v2, (float2)((float)(int)i + 0.5f - s * uu, (float)(int)j - s * q.b_0r), d);
}

// init: still water up to P->level, eta = max(level - g, 0), v = 0.
__kernel void init(PP P, F g, F eta, F v1, F v2) {
    const uint i = get_global_id(0), j = get_global_id(1);
    if (i < P->nx && j < P->ny) {
        const uint c = j * P->nx + i;
        eta[c] = fmax_f(P->level - g[c], 0.0f);
    }
    if (i <= P->nx && j < P->ny) v1[j * (P->nx + 1u) + i] = 0.0f;
    if (i < P->nx && j <= P->ny) v2[j * P->nx + i] = 0.0f;
}

// Stores the advected velocities of x-face (i, j) (i <= nx, j < ny) and y-face (i, j) (i < nx,
// j <= ny), both schemes' advection (store_advected_faces of the WGSL).
static void store_advected_faces(PP P, F v1, F v2, F v1b, F v2b, Stencil q, uint i, uint j, float s, Dims d) {
    if (i <= P->nx && j < P->ny) v1b[j * (P->nx + 1u) + i] = advect_v1(P, v1, q, i, j, s, d);
    if (i < P->nx && j <= P->ny) v2b[j * P->nx + i] = advect_v2(P, v2, q, i, j, s, d);
}

// advect_slides - slide "advect(eta), advect(v1), advect(v2)": q_b(x) = q(x - dt v(x)),
// bilinear, all three fields in one pass.
__kernel void advect_slides(PP P, F eta, F v1, F v2, F eta2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    const float s = step_dt(P, stats) / P->dx;
    const Stencil q = stencil(P, v1, v2, i, j);
    const Dims d = dims(P);
    store_advected_faces(P, v1, v2, v1b, v2b, q, i, j, s, d);
    if (i < P->nx && j < P->ny) {
        const float u = lerp1(q.a_r0, q.a_r1, 0.5f); // v1(i, j), v1(i+1, j)
        const float v = lerp1(q.b_0r, q.b_1r, 0.5f); // v2(i, j), v2(i, j+1)
        eta2[j * P->nx + i] = sample_eta(P, eta, (float2)((float)(int)i + 0.5f - s * u, (float)(int)j + 0.5f - s * v), d);
    }
}

// advect_volume - advects v only and copies eta (its fluxes move the water).
__kernel void advect_volume(PP P, F eta, F v1, F v2, F eta2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    const float s = step_dt(P, stats) / P->dx;
    store_advected_faces(P, v1, v2, v1b, v2b, stencil(P, v1, v2, i, j), i, j, s, dims(P));
    if (i < P->nx && j < P->ny) {
        const uint c = j * P->nx + i;
        eta2[c] = eta[c];
    }
}

// Outflow limiter of cell (i, j): 1 / max(1, dt/dx * sum of outgoing speeds).
static float outflow_limit(PP P, __global const float* v1b, __global const float* v2b, uint i, uint j, float s) {
    const uint w = P->nx + 1u;
    const float out_speed = fmax_f(v1b[j * w + i + 1u], 0.0f) + fmax_f(-v1b[j * w + i], 0.0f)
        + fmax_f(v2b[(j + 1u) * P->nx + i], 0.0f) + fmax_f(-v2b[j * P->nx + i], 0.0f);
    const float o = s * out_speed;
    return o > 1.0f ? 1.0f / o : 1.0f;
}

// The upwind cell of face k (velocity u) along a row or column of n cells (upwind of the WGSL).
static uint upwind(float u, uint k, uint n) {
    return (u > 0.0f && k > 0u) ? k - 1u : min_u(k, n - 1u);
}

// Upwinded flux through x-face (i, j): 0 on the walls; on an open side the upwind cell of a
// boundary face is the cell inside (the cell outside taken equal to it).
static float flux_x(PP P, __global const float* eta2, __global const float* v1b, __global const float* v2b, uint i, uint j, float s) {
    if ((i == 0u || i >= P->nx) && P->boundary == 0u) return 0.0f;
    const float u = v1b[j * (P->nx + 1u) + i];
    const uint up = upwind(u, i, P->nx);
    return u * eta2[j * P->nx + up] * outflow_limit(P, v1b, v2b, up, j, s);
}

// Upwinded flux through y-face (i, j), as flux_x.
static float flux_y(PP P, __global const float* eta2, __global const float* v1b, __global const float* v2b, uint i, uint j, float s) {
    if ((j == 0u || j >= P->ny) && P->boundary == 0u) return 0.0f;
    const float u = v2b[j * P->nx + i];
    const uint up = upwind(u, j, P->ny);
    return u * eta2[up * P->nx + i] * outflow_limit(P, v1b, v2b, i, up, s);
}

// height_volume - upwinded fluxes, eta >= 0, up the work item's strip of rows (the flux
// through the face between two rows computed once).
__kernel void height_volume(PP P, F eta, F eta2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j0 = get_global_id(1) * ROWS;
    if (i >= P->nx) return;
    const float s = step_dt(P, stats) / P->dx;
    float below = flux_y(P, eta2, v1b, v2b, i, j0, s);
    for (uint j = j0; j < j0 + ROWS && j < P->ny; j++) {
        const float above = flux_y(P, eta2, v1b, v2b, i, j + 1u, s);
        const uint c = j * P->nx + i;
        const float net = (flux_x(P, eta2, v1b, v2b, i + 1u, j, s) - flux_x(P, eta2, v1b, v2b, i, j, s)) + (above - below);
        eta[c] = fmax_f(eta2[c] - s * net, 0.0f);
        below = above;
    }
}

// New velocity on a face from the surfaces behind (hl) and ahead (hr), depths el, er of those
// cells: slide "v <- v - dt a (h_r - h_l)/dx", damping factor keep; with wet_dry a dry higher
// cell exerts no force and nothing flows (v = 0).
static float face_velocity(PP P, float vb, float hl, float hr, float el, float er, float dt, float keep, bool wet_dry) {
    const float v = (vb - dt * P->a * (hr - hl) / P->dx) * keep;
    const float upper = hl > hr ? el : er;
    return (wet_dry && upper <= DRY) ? 0.0f : v;
}

// Open boundary (P->boundary = 1): Sommerfeld radiation condition dv/dt + c dv/dn = 0 for the
// normal velocity on a boundary face, c = sqrt(a d) over the depth d of the cell inside, upwind:
// v_b <- (v_b - r (v_b - v_in)) keep, r = min(1, sqrt(a d) dt / dx), v_in on the next face
// inwards; shut (volume scheme, dry cell inside) lets nothing through (open_rate,
// open_face of the WGSL).
static float open_rate(PP P, float d, float dt) {
    return fmin_f(1.0f, sqrt_f(P->a * fmax_f(d, 0.0f)) * dt / P->dx);
}

static float open_face(float vb, float vin, float r, float keep, bool shut) {
    return shut ? 0.0f : (vb - r * (vb - vin)) * keep;
}

// The faces of work item (i, j): x-face (i, j) and y-face (i, j), advected velocities u and w,
// between cell (i, j) ahead (surface h, depth e) and the cell behind, (i-1, j) (hx, ex) or
// (i, j-1) (hy, ey); on the sides (slide "boundary") 0 with reflecting walls (v.n = 0), or ou,
// ow (open_face) with P->boundary = 1; keep = max(0, 1 - damping dt).
static void store_faces(PP P, F v1, F v2, uint i, uint j, float u, float w, float ou, float ow, float h, float hx, float hy, float e, float ex, float ey, float dt, float keep, bool wet_dry) {
    const bool open = P->boundary == 1u;
    if (i <= P->nx && j < P->ny)
        v1[j * (P->nx + 1u) + i] = (i > 0u && i < P->nx) ? face_velocity(P, u, hx, h, ex, e, dt, keep, wet_dry) : (open ? ou : 0.0f);
    if (i < P->nx && j <= P->ny)
        v2[j * P->nx + i] = (j > 0u && j < P->ny) ? face_velocity(P, w, hy, h, ey, e, dt, keep, wet_dry) : (open ? ow : 0.0f);
}

// eta after the slides height update of a cell with advected depth e2 and advected face
// velocities l, r (left, right) and b, t (below, above) - slide "eta <- eta - eta div(v) dt",
// div(v) = (r - l + t - b) / dx.
static float slides_eta(PP P, float e2, float l, float r, float b, float t, float dt) {
    const float div = ((r - l) + (t - b)) / P->dx;
    return e2 - e2 * div * dt;
}

// What a row of a strip hands to the next (Row of the WGSL): new eta e and surface h of cell
// (ir, jr), advected v2 on the upper faces of cells (ir, jr) and (ix, jr), and on the lower face
// of (ir, jr) (lo).
typedef struct { float e, h, t, tx, lo; } Row;

// Row j of height_velocity_slides given the row below p (hv_slides_row of the WGSL: the new eta
// of cell (ir, jr), written, and of (ix, jr); then the thread's two faces and the walls).
static Row hv_slides_row(PP P, F g, F eta, F v1, F v2, F eta2, F v1b, F v2b, Row p, uint i, uint j, float dt, float keep) {
    const uint nx = P->nx, w = nx + 1u;
    const uint ir = min_u(i, nx - 1u), ix = max_u(ir, 1u) - 1u, jr = min_u(j, P->ny - 1u);
    const uint c = jr * nx + ir, cx = jr * nx + ix;
    const float u0 = v1b[jr * w + ix], u1 = v1b[jr * w + ir], u2 = v1b[jr * w + ir + 1u];
    const float t = v2b[(jr + 1u) * nx + ir], tx = v2b[(jr + 1u) * nx + ix];
    const float e2 = eta2[c];
    const float e = slides_eta(P, e2, u1, u2, p.t, t, dt);
    const float ex = slides_eta(P, eta2[cx], u0, u1, p.tx, tx, dt);
    const float h = e + g[c];
    if (i < nx && j < P->ny) eta[c] = e;
    // open sides: own face and the face inside it; depth eta2 of cell (ir, jr)
    const float r = open_rate(P, e2, dt);
    const float ou = open_face(i >= nx ? u2 : u1, i >= nx ? u1 : u2, r, keep, false);
    const float ow = open_face(j >= P->ny ? t : p.t, j >= P->ny ? p.lo : t, r, keep, false);
    store_faces(P, v1, v2, i, j, u1, p.t, ou, ow, h, ex + g[cx], p.h, e, ex, p.e, dt, keep, false);
    const Row next = {e, h, t, tx, p.t};
    return next;
}

// height_velocity_slides - the slides height and velocity updates fused in one pass, up the
// work item's strip of ROWS rows: per row the new eta of its cell (written) and of the cell
// behind it in x, the cell below being the previous row's (the first row computes it), then
// slide "v1 += -dt a dh/dx, v2 += -dt a dh/dy" on its faces and the reflecting walls.
__kernel void height_velocity_slides(PP P, F g, F eta, F v1, F v2, F eta2, F v1b, F v2b, F stats) {
    const uint i = get_global_id(0), j = get_global_id(1) * ROWS;
    const float dt = step_dt(P, stats);
    const float keep = fmax_f(0.0f, 1.0f - P->damping * dt);
    const uint nx = P->nx, w = nx + 1u;
    const uint ir = min_u(i, nx - 1u), ix = max_u(ir, 1u) - 1u;
    const uint jr = min_u(j, P->ny - 1u), jy = max_u(jr, 1u) - 1u;
    const uint cy = jy * nx + ir;
    const float ey = slides_eta(P, eta2[cy], v1b[jy * w + ir], v1b[jy * w + ir + 1u], v2b[jy * nx + ir], v2b[(jy + 1u) * nx + ir], dt);
    const float b = v2b[jr * nx + ir];
    Row r = {ey, ey + g[cy], b, v2b[jr * nx + ix], b};
    for (uint k = 0u; k < ROWS; k++) r = hv_slides_row(P, g, eta, v1, v2, eta2, v1b, v2b, r, i, j + k, dt, keep);
    add_time(P, stats);
}

// velocity_volume - slide "v1 += -dt a dh/dx, v2 += -dt a dh/dy" on the interior faces
// with the wet/dry rules, and the reflecting walls, up the work item's strip (eta and g of the
// cell below are the previous row's).
__kernel void velocity_volume(PP P, F g, F eta, F v1, F v2, F v1b, F v2b, F stats) {
    const uint i = get_global_id(0), j0 = get_global_id(1) * ROWS;
    const float dt = step_dt(P, stats);
    const float keep = fmax_f(0.0f, 1.0f - P->damping * dt);
    const uint nx = P->nx, ir = min_u(i, nx - 1u), ix = max_u(ir, 1u) - 1u, iu = min_u(i, nx);
    const uint cy = (max_u(min_u(j0, P->ny - 1u), 1u) - 1u) * nx + ir;
    float ey = eta[cy];
    float hy = ey + g[cy];
    for (uint j = j0; j < j0 + ROWS; j++) {
        const uint jr = min_u(j, P->ny - 1u);
        const uint c = jr * nx + ir, cx = jr * nx + ix, jc = min_u(j, P->ny);
        const float e = eta[c], ex = eta[cx];
        const float h = e + g[c];
        const float u = v1b[jr * (nx + 1u) + iu], w = v2b[jc * nx + ir];
        const float r = open_rate(P, e, dt);
        const float ou = open_face(u, v1b[jr * (nx + 1u) + (iu == 0u ? 1u : max_u(iu, 1u) - 1u)], r, keep, e <= DRY);
        const float ow = open_face(w, v2b[(jc == 0u ? 1u : max_u(jc, 1u) - 1u) * nx + ir], r, keep, e <= DRY);
        store_faces(P, v1, v2, i, j, u, w, ou, ow, h, ex + g[cx], hy, e, ex, ey, dt, keep, true);
        ey = e;
        hy = h;
    }
    add_time(P, stats);
}

// --- Scheme 2 "momentum": Stelling & Duinmeijer (2003), explicit, first order (see the WGSL):
// fluxes_momentum (eta2 = eta * outflow limit, v1b, v2b = v1, v2), height_momentum (eta from
// the upwinded fluxes v * eta2, in place), velocity_momentum (momentum-conservative advection,
// pressure gradient of the new surface, wet/dry by the upwind depth, the sides).

#define DRY_MOMENTUM 1e-6f

// fluxes_momentum - eta2 = eta * beta (outflow_limit of the current velocities), old v kept.
__kernel void fluxes_momentum(PP P, F eta, F v1, F v2, F eta2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    if (i < P->nx && j < P->ny) {
        const uint c = j * P->nx + i;
        eta2[c] = eta[c] * outflow_limit(P, v1, v2, i, j, step_dt(P, stats) / P->dx);
    }
    if (i <= P->nx && j < P->ny) {
        const uint k = j * (P->nx + 1u) + i;
        v1b[k] = v1[k];
    }
    if (i < P->nx && j <= P->ny) {
        const uint k = j * P->nx + i;
        v2b[k] = v2[k];
    }
}

// Volume flux through x-face (i, j) of the momentum scheme: v1b times eta2 of the upwind cell;
// 0 on the walls, the cell inside upwind on an open side.
static float flux_x_momentum(PP P, __global const float* eta2, __global const float* v1b, uint i, uint j) {
    if ((i == 0u || i >= P->nx) && P->boundary == 0u) return 0.0f;
    const float u = v1b[j * (P->nx + 1u) + i];
    return u * eta2[j * P->nx + upwind(u, i, P->nx)];
}

// Volume flux through y-face (i, j), as flux_x_momentum.
static float flux_y_momentum(PP P, __global const float* eta2, __global const float* v2b, uint i, uint j) {
    if ((j == 0u || j >= P->ny) && P->boundary == 0u) return 0.0f;
    const float u = v2b[j * P->nx + i];
    return u * eta2[upwind(u, j, P->ny) * P->nx + i];
}

// height_momentum - eta <- max(eta - dt/dx (F1[i+1] - F1[i] + F2[j+1] - F2[j]), 0), in place.
__kernel void height_momentum(PP P, F eta, F eta2, F v1b, F v2b, __global const float* stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    if (i >= P->nx || j >= P->ny) return;
    const float s = step_dt(P, stats) / P->dx;
    const uint c = j * P->nx + i;
    const float net = (flux_x_momentum(P, eta2, v1b, i + 1u, j) - flux_x_momentum(P, eta2, v1b, i, j))
        + (flux_y_momentum(P, eta2, v2b, i, j + 1u) - flux_y_momentum(P, eta2, v2b, i, j));
    eta[c] = fmax_f(eta[c] - s * net, 0.0f);
}

// Momentum-conservative advection of the velocity u of a face (momentum_advection of the WGSL).
static float momentum_advection(PP P, float u, float qa, float qb, float ua, float ub, float qc, float qd, float uc, float ud, float hbar) {
    if (hbar <= DRY_MOMENTUM) return 0.0f;
    const float num = (qb * (ub - u) - qa * (ua - u)) + (qd * (ud - u) - qc * (uc - u));
    return num / (P->dx * hbar);
}

// New velocity of an interior face (momentum_face of the WGSL): 0 when its upwind cell is dry.
static float momentum_face(PP P, float vb, float hl, float hr, float el, float er, float dt, float keep) {
    const float v = (vb - dt * P->a * (hr - hl) / P->dx) * keep;
    const float up = v > 0.0f ? el : er;
    return up <= DRY_MOMENTUM ? 0.0f : v;
}

// velocity_momentum - the x-face and y-face (i, j): interior faces by momentum_advection and
// momentum_face; the sides 0 (walls) or open_face of the old velocity.
__kernel void velocity_momentum(PP P, F g, F eta, F v1, F v2, F eta2, F v1b, F v2b, F stats) {
    const uint i = get_global_id(0), j = get_global_id(1);
    const uint nx = P->nx, ny = P->ny, w = nx + 1u;
    const float dt = step_dt(P, stats);
    const float keep = fmax_f(0.0f, 1.0f - P->damping * dt);
    const bool open = P->boundary == 1u;
    if (i <= nx && j < ny) {
        const uint k = j * w + i;
        const float u = v1b[k];
        float out = 0.0f;
        if (i > 0u && i < nx) {
            const float qa = (flux_x_momentum(P, eta2, v1b, i - 1u, j) + flux_x_momentum(P, eta2, v1b, i, j)) * 0.5f;
            const float qb = (flux_x_momentum(P, eta2, v1b, i, j) + flux_x_momentum(P, eta2, v1b, i + 1u, j)) * 0.5f;
            const float ua = qa > 0.0f ? v1b[k - 1u] : u;
            const float ub = qb > 0.0f ? u : v1b[k + 1u];
            const float qc = (flux_y_momentum(P, eta2, v2b, i - 1u, j) + flux_y_momentum(P, eta2, v2b, i, j)) * 0.5f;
            const float qd = (flux_y_momentum(P, eta2, v2b, i - 1u, j + 1u) + flux_y_momentum(P, eta2, v2b, i, j + 1u)) * 0.5f;
            const float uc = qc > 0.0f ? v1b[(max_u(j, 1u) - 1u) * w + i] : u;
            const float ud = qd > 0.0f ? u : v1b[min_u(j + 1u, ny - 1u) * w + i];
            const uint cl = j * nx + i - 1u;
            const float el = eta[cl], er = eta[cl + 1u];
            const float vb = u - dt * momentum_advection(P, u, qa, qb, ua, ub, qc, qd, uc, ud, (el + er) * 0.5f);
            out = momentum_face(P, vb, el + g[cl], er + g[cl + 1u], el, er, dt, keep);
        } else if (open) {
            const float d = eta[j * nx + min_u(i, nx - 1u)];
            out = open_face(u, v1b[i == 0u ? k + 1u : k - 1u], open_rate(P, d, dt), keep, d <= DRY_MOMENTUM);
        }
        v1[k] = out;
    }
    if (i < nx && j <= ny) {
        const uint k = j * nx + i;
        const float u = v2b[k];
        float out = 0.0f;
        if (j > 0u && j < ny) {
            const float qa = (flux_y_momentum(P, eta2, v2b, i, j - 1u) + flux_y_momentum(P, eta2, v2b, i, j)) * 0.5f;
            const float qb = (flux_y_momentum(P, eta2, v2b, i, j) + flux_y_momentum(P, eta2, v2b, i, j + 1u)) * 0.5f;
            const float ua = qa > 0.0f ? v2b[k - nx] : u;
            const float ub = qb > 0.0f ? u : v2b[k + nx];
            const float qc = (flux_x_momentum(P, eta2, v1b, i, j - 1u) + flux_x_momentum(P, eta2, v1b, i, j)) * 0.5f;
            const float qd = (flux_x_momentum(P, eta2, v1b, i + 1u, j - 1u) + flux_x_momentum(P, eta2, v1b, i + 1u, j)) * 0.5f;
            const float uc = qc > 0.0f ? v2b[j * nx + max_u(i, 1u) - 1u] : u;
            const float ud = qd > 0.0f ? u : v2b[j * nx + min_u(i + 1u, nx - 1u)];
            const uint cb = (j - 1u) * nx + i;
            const float eb = eta[cb], et = eta[cb + nx];
            const float vb = u - dt * momentum_advection(P, u, qa, qb, ua, ub, qc, qd, uc, ud, (eb + et) * 0.5f);
            out = momentum_face(P, vb, eb + g[cb], et + g[cb + nx], eb, et, dt, keep);
        } else if (open) {
            const float d = eta[min_u(j, ny - 1u) * nx + i];
            out = open_face(u, v2b[j == 0u ? k + nx : k - nx], open_rate(P, d, dt), keep, d <= DRY_MOMENTUM);
        }
        v2[k] = out;
    }
    add_time(P, stats);
}

// brush: adds amount * max(0, 1 - d^2/r^2) to eta (mode 0, eta >= 0) or g (mode 1).
__kernel void brush(PP P, F g, F eta) {
    const uint i = get_global_id(0), j = get_global_id(1);
    if (i >= P->nx || j >= P->ny) return;
    const float dxc = ((float)i + 0.5f) * P->dx - P->brush_x;
    const float dyc = ((float)j + 0.5f) * P->dx - P->brush_y;
    const float q = (dxc * dxc + dyc * dyc) / (P->brush_r * P->brush_r);
    const float w = fmax_f(0.0f, 1.0f - q);
    if (w <= 0.0f) return;
    const uint c = j * P->nx + i;
    if (P->brush_mode == 0u) {
        eta[c] = fmax_f(eta[c] + P->brush_amount * w, 0.0f);
    } else {
        g[c] = g[c] + P->brush_amount * w;
    }
}
