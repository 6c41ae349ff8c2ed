// Shallow water (Saint-Venant) on a staggered MAC grid, slides 35–49.
//
// Grid of nx × ny cells of side dx (m). Cell (i, j) has its centre at ((i + ½) dx, (j + ½) dx).
//   eta[j·nx + i]        water depth η (m) at the cell centre          (nx · ny values)
//   g[j·nx + i]          ground height g (m) at the cell centre        (nx · ny values)
//   v1[j·(nx+1) + i]     x velocity (m/s) on the x-face at (i dx, (j + ½) dx)  ((nx+1) · ny)
//   v2[j·nx + i]         y velocity (m/s) on the y-face at ((i + ½) dx, j dx)  (nx · (ny+1))
//   h = η + g            the water surface (m)
// eta2, v1b, v2b hold the advected fields between the passes of a step.
//
// One step is three passes (the host dispatches them in this order; two for "slides", see
// below), one entry point per scheme so that no kernel carries the other scheme's code
// (SwiftShader, a CPU, runs both sides of a branch whenever it cannot prove the branch uniform):
//   [stats_partial, stats_final]  auto dt only: dt = C·dx/(|v|max + √(a·hmax))  (stats.wgsl)
//   advect_*    semi-Lagrangian advection of v1, v2 (and η for "slides")  → eta2, v1b, v2b
//   height_*    η update from the advected fields                         → eta
//   velocity_*  v update from the pressure gradient −a ∇h, and the boundary faces: reflecting
//               walls (v1 = 0 on x = 0, L_x; v2 = 0 on y = 0, L_y), or with P.boundary = 1
//               the open (radiation) condition of open_face                → v1, v2
// The slides scheme fuses the last two into height_velocity_slides (two passes per step); the
// volume one keeps three (its fluxes would cost three times over in a fused pass).
// Scheme 0 "slides" is the slides' pseudo-code (with its typos fixed); scheme 1 "volume"
// (named "conservative" until the momentum scheme came) updates η from upwinded face fluxes
// (volume conserved, η ≥ 0) and applies the wet/dry rules on the faces, but its velocities are
// still advected semi-Lagrangian: momentum is not conserved, so its bores run too slowly.
// Scheme 2 "momentum" (Stelling & Duinmeijer's staggered scheme, see "Scheme 2" below) replaces
// the advection by a momentum-conservative one: fluxes_momentum, height_momentum,
// velocity_momentum.
//
// kernels-cl/shallow_water/water.cl is the OpenCL twin (same names, same argument order);
// validation/shallow_water/water.py holds the numpy reference. All evaluate the same f32 expressions in the
// same order, except where a kernel reuses a value it has already loaded or computed (Stencil,
// the fused height update, the rows of a strip, see ROWS): there the result is the same value.
// Storage is scalar f32 arrays only (no vec3 in storage).
//
// The interface that the hosts (sim.ts, core-rs runner.rs, validation/shallow_water/water.py)
// use is declared once in kernels.json beside this file: the fields of Params in order, the
// bindings, ROWS and S_DT, each entry point's workgroup size, the passes of each scheme and the
// bytes they move per cell. The hosts pack Params and dispatch from it; this struct, the
// bindings and the constants below stay hand-written, and core-rs/tests/shallow_water/
// interface.rs compares them with kernels.json through naga (the OpenCL twin's are compared by
// validation/common/test_kernel_ports.py).

struct Params {
    nx: u32,           // cells along x
    ny: u32,           // cells along y
    scheme: u32,       // 0 slides, 1 volume, 2 momentum
    auto_dt: u32,      // 1: dt = stats[S_DT] (computed by stats_final), 0: dt = P.dt
    dx: f32,           // cell size (m)
    dt: f32,           // time step (s); with auto_dt, the largest step allowed
    a: f32,            // gravity a (m/s²)
    damping: f32,      // velocity damping (1/s): v ← v · max(0, 1 − damping·dt)
    cfl: f32,          // Courant number C of the auto dt
    level: f32,        // water surface (m) that `init` fills to
    brush_mode: u32,   // 0 water (η), 1 terrain (g)
    boundary: u32,     // 0 "walls" (reflecting), 1 "open" (absorbing: see open_face)
    brush_x: f32,      // brush centre x (m)
    brush_y: f32,      // brush centre y (m)
    brush_r: f32,      // brush radius (m)
    brush_amount: f32, // height (m) added at the brush centre (negative removes)
}

@group(0) @binding(0) var<uniform> P: Params;
@group(0) @binding(1) var<storage, read_write> g: array<f32>;
@group(0) @binding(2) var<storage, read_write> eta: array<f32>;
@group(0) @binding(3) var<storage, read_write> v1: array<f32>;
@group(0) @binding(4) var<storage, read_write> v2: array<f32>;
@group(0) @binding(5) var<storage, read_write> eta2: array<f32>;
@group(0) @binding(6) var<storage, read_write> v1b: array<f32>;
@group(0) @binding(7) var<storage, read_write> v2b: array<f32>;
@group(0) @binding(8) var<storage, read_write> stats: array<f32>;

/// Index of the auto time step in `stats` (see stats.wgsl).
const S_DT: u32 = 4u;
/// A cell with η at most this (m) is dry (volume scheme).
const DRY: f32 = 1e-4;
/// Rows per thread of the strip kernels (height_velocity_slides, height_volume,
/// velocity_volume): thread (i, t) handles the faces and cells (i, j) of the strip of rows
/// j = ROWS·t … ROWS·t + ROWS − 1 (rows past ny do nothing). Neighbouring rows of a strip share
/// what they both need (the slides step's new η and the advected v2 between them, the
/// volume scheme's flux through the face between them), loaded or computed once; on a CPU such as
/// SwiftShader every storage load is a bounds-checked gather. The other kernels do one row.
const ROWS: u32 = 4u;
// The grid kernels run in workgroups of 16 × 16 invocations (chosen by measurement on
// SwiftShader, see docs/benchmarks.md "Shallow water"; written as literals: wgpu 30 does not find
// the entry points of a module whose @workgroup_size names constants). The hosts dispatch
// ⌈(nx+1)/16⌉ × ⌈(ny+1)/16⌉ workgroups, ⌈(nx+1)/16⌉ × ⌈(ny+1)/64⌉ for the strip kernels (ROWS = 4
// rows per invocation), from the workgroup_size and rows of each entry in kernels.json.

/// Index of the simulated time in `stats`: the last pass of each step adds its dt (add_time).
const S_TIME: u32 = 7u;

/// The last pass of a step: thread (0, 0) adds the step's dt to the simulated time
/// stats[S_TIME] (the other threads only read stats[S_DT], a different value).
fn add_time(id: vec3<u32>) {
    if (id.x == 0u && id.y == 0u) {
        stats[S_TIME] = stats[S_TIME] + step_dt();
    }
}

/// The time step of this step (s).
fn step_dt() -> f32 {
    if (P.auto_dt != 0u) {
        return stats[S_DT];
    }
    return P.dt;
}

/// Bilinear weights: (1 − f) a + f b.
fn lerp1(a: f32, b: f32, f: f32) -> f32 {
    return (1.0 - f) * a + f * b;
}

/// The grid sizes as floats for cell_of: nx0 = nx, nx1 = nx − 1, nx2 = nx − 2, ny likewise
/// (converted once per invocation: SwiftShader evaluates every u32 → f32 conversion per lane).
struct Dims { nx0: f32, nx1: f32, nx2: f32, ny0: f32, ny1: f32, ny2: f32 }

fn dims() -> Dims {
    let nx = f32(i32(P.nx));
    let ny = f32(i32(P.ny));
    return Dims(nx, nx - 1.0, nx - 2.0, ny, ny - 1.0, ny - 2.0);
}

/// Lower sample index and fraction of a coordinate u on samples 0..m−1 (clamped to the grid),
/// with hi = m − 1 and lo = m − 2.
fn cell_of(u: f32, hi: f32, lo: f32) -> vec2<f32> {
    let uc = clamp(u, 0.0, hi);
    let i0 = min(floor(uc), lo);
    return vec2<f32>(i0, uc - i0);
}

/// Index k = row · w + column of the lower corner of a bilinear sample (i32 conversions: the
/// values are small and ≥ 0, and signed conversions are single instructions on a CPU).
fn corner(cx: vec2<f32>, cy: vec2<f32>, w: u32) -> u32 {
    return u32(i32(cy.x) * i32(w) + i32(cx.x));
}

/// η at grid position p (in cells, origin at the grid corner), bilinear, clamped.
fn sample_eta(p: vec2<f32>, d: Dims) -> f32 {
    let cx = cell_of(p.x - 0.5, d.nx1, d.nx2);
    let cy = cell_of(p.y - 0.5, d.ny1, d.ny2);
    let k = corner(cx, cy, P.nx);
    let bottom = lerp1(eta[k], eta[k + 1u], cx.y);
    let top = lerp1(eta[k + P.nx], eta[k + P.nx + 1u], cx.y);
    return lerp1(bottom, top, cy.y);
}

/// v1 at grid position p, bilinear on the x-faces, clamped.
fn sample_v1(p: vec2<f32>, d: Dims) -> f32 {
    let w = P.nx + 1u;
    let cx = cell_of(p.x, d.nx0, d.nx1);
    let cy = cell_of(p.y - 0.5, d.ny1, d.ny2);
    let k = corner(cx, cy, w);
    let bottom = lerp1(v1[k], v1[k + 1u], cx.y);
    let top = lerp1(v1[k + w], v1[k + w + 1u], cx.y);
    return lerp1(bottom, top, cy.y);
}

/// v2 at grid position p, bilinear on the y-faces, clamped.
fn sample_v2(p: vec2<f32>, d: Dims) -> f32 {
    let cx = cell_of(p.x - 0.5, d.nx1, d.nx2);
    let cy = cell_of(p.y, d.ny0, d.ny1);
    let k = corner(cx, cy, P.nx);
    let bottom = lerp1(v2[k], v2[k + 1u], cx.y);
    let top = lerp1(v2[k + P.nx], v2[k + P.nx + 1u], cx.y);
    return lerp1(bottom, top, cy.y);
}

/// init: still water up to the surface P.level, η = max(level − g, 0), v = 0.
@compute @workgroup_size(16, 16)
fn init(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    if (i < P.nx && j < P.ny) {
        let c = j * P.nx + i;
        eta[c] = max(P.level - g[c], 0.0);
    }
    if (i <= P.nx && j < P.ny) {
        v1[j * (P.nx + 1u) + i] = 0.0;
    }
    if (i < P.nx && j <= P.ny) {
        v2[j * P.nx + i] = 0.0;
    }
}

/// The 8 face velocities around thread (i, j) that the advection pass reads at the face and
/// cell centres, each loaded once, every index clamped into its array (threads on the walls or
/// past the grid read values that they do not use, or that get weight 0):
///   v1 at columns i and i1 = min(i + 1, nx) on rows jl = max(j, 1) − 1 and jr = min(j, ny − 1),
///   v2 at columns il = max(i, 1) − 1 and ir = min(i, nx − 1) on rows j and j1 = min(j + 1, ny).
/// Inside the grid these are the four neighbours of sample_v2 at an x-face centre (i, j + ½)
/// and of sample_v1 at a y-face centre (i + ½, j). On a wall cell_of gives one of a pair weight 0;
/// the pair then holds the other sample twice, which gives the same value.
struct Stencil {
    a_l0: f32, a_l1: f32, a_r0: f32, a_r1: f32, // v1(i, jl), v1(i1, jl), v1(i, jr), v1(i1, jr)
    b_0l: f32, b_0r: f32, b_1l: f32, b_1r: f32, // v2(il, j), v2(ir, j), v2(il, j1), v2(ir, j1)
}

fn stencil(i: u32, j: u32) -> Stencil {
    let nx = P.nx;
    let ny = P.ny;
    let w = nx + 1u;
    let ic = min(i, nx);
    let jc = min(j, ny);
    let i1 = min(ic + 1u, nx);
    let jl = max(jc, 1u) - 1u;
    let jr = min(jc, ny - 1u);
    let il = max(ic, 1u) - 1u;
    let ir = min(ic, nx - 1u);
    let j1 = min(jc + 1u, ny);
    return Stencil(v1[jl * w + ic], v1[jl * w + i1], v1[jr * w + ic], v1[jr * w + i1],
                   v2[jc * nx + il], v2[jc * nx + ir], v2[j1 * nx + il], v2[j1 * nx + ir]);
}

/// Fraction that cell_of gives at the centre of face k of m cells (coordinate k − ½ on m
/// samples): 0 at k = 0, 1 at k = m, ½ in between.
fn wall_frac(k: u32, m: u32) -> f32 {
    return select(select(0.5, 1.0, k >= m), 0.0, k == 0u);
}

/// Advected x velocity of x-face (i, j), i ≤ nx, j < ny — slide "advect(v1)": v1 at the point
/// p − s·v(p), p the face centre, s = Δt/dx. At p itself v1 is the face's own value (q.a_r0) and
/// v2 the bilinear mean of its four neighbours (what sample_v2 returns at p).
fn advect_v1(q: Stencil, i: u32, j: u32, s: f32, d: Dims) -> f32 {
    let fx = wall_frac(i, P.nx);
    let vv = lerp1(lerp1(q.b_0l, q.b_0r, fx), lerp1(q.b_1l, q.b_1r, fx), 0.5);
    return sample_v1(vec2<f32>(f32(i32(i)) - s * q.a_r0, f32(i32(j)) + 0.5 - s * vv), d);
}

/// Advected y velocity of y-face (i, j), i < nx, j ≤ ny — slide "advect(v2)", as advect_v1.
fn advect_v2(q: Stencil, i: u32, j: u32, s: f32, d: Dims) -> f32 {
    let fy = wall_frac(j, P.ny);
    let uu = lerp1(lerp1(q.a_l0, q.a_l1, 0.5), lerp1(q.a_r0, q.a_r1, 0.5), fy);
    return sample_v2(vec2<f32>(f32(i32(i)) + 0.5 - s * uu, f32(i32(j)) - s * q.b_0r), d);
}

/// Stores the advected velocities of x-face (i, j) (i ≤ nx, j < ny) and y-face (i, j) (i < nx,
/// j ≤ ny), both schemes' advection.
fn store_advected_faces(q: Stencil, i: u32, j: u32, s: f32, d: Dims) {
    if (i <= P.nx && j < P.ny) {
        v1b[j * (P.nx + 1u) + i] = advect_v1(q, i, j, s, d);
    }
    if (i < P.nx && j <= P.ny) {
        v2b[j * P.nx + i] = advect_v2(q, i, j, s, d);
    }
}

/// Row j of advect_slides: the two faces, and η of cell (i, j) at the cell centre p − s·v(p),
/// where v1 and v2 are the means of the two faces on either side.
fn advect_slides_row(q: Stencil, i: u32, j: u32, s: f32, d: Dims) {
    store_advected_faces(q, i, j, s, d);
    if (i < P.nx && j < P.ny) {
        let u = lerp1(q.a_r0, q.a_r1, 0.5); // v1(i, j), v1(i + 1, j)
        let v = lerp1(q.b_0r, q.b_1r, 0.5); // v2(i, j), v2(i, j + 1)
        eta2[j * P.nx + i] = sample_eta(vec2<f32>(f32(i32(i)) + 0.5 - s * u, f32(i32(j)) + 0.5 - s * v), d);
    }
}

/// advect_slides — slide "advect(η), advect(v1), advect(v2)": q_b(x) = q(x − Δt·v(x)),
/// bilinear, all three fields in one pass; one row per thread (strips of rows sharing the
/// stencil loads were slower on SwiftShader, see docs/benchmarks.md "Shallow water").
@compute @workgroup_size(16, 16)
fn advect_slides(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    let s = step_dt() / P.dx;
    advect_slides_row(stencil(i, j), i, j, s, dims());
}

/// Row j of advect_volume: the two faces, and η of cell (i, j) copied.
fn advect_volume_row(q: Stencil, i: u32, j: u32, s: f32, d: Dims) {
    store_advected_faces(q, i, j, s, d);
    if (i < P.nx && j < P.ny) {
        let c = j * P.nx + i;
        eta2[c] = eta[c];
    }
}

/// advect_volume — advects v only and copies η (its fluxes move the water); one row per
/// thread as advect_slides.
@compute @workgroup_size(16, 16)
fn advect_volume(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    let s = step_dt() / P.dx;
    advect_volume_row(stencil(i, j), i, j, s, dims());
}

/// Outflow limiter of cell (i, j) (volume scheme): 1 / max(1, Δt/dx · Σ outgoing speeds),
/// so that the cell never sends out more water than it holds.
fn outflow_limit(i: u32, j: u32, s: f32) -> f32 {
    let w = P.nx + 1u;
    return outflow_factor(v1b[j * w + i + 1u], v1b[j * w + i], v2b[(j + 1u) * P.nx + i], v2b[j * P.nx + i], s);
}

/// 1 / max(1, s · Σ outgoing speeds) of a cell whose right, left, top and bottom faces have the
/// velocities given (outflow_limit, outflow_limit_now).
fn outflow_factor(right: f32, left: f32, top: f32, bottom: f32, s: f32) -> f32 {
    let o = s * (max(right, 0.0) + max(-left, 0.0) + max(top, 0.0) + max(-bottom, 0.0));
    if (o > 1.0) {
        return 1.0 / o;
    }
    return 1.0;
}

/// The upwind cell of face k (velocity u) along a row or column of n cells: k − 1 when u > 0
/// (and k > 0), else k (min(k, n − 1) on the last face: the cell inside).
fn upwind(u: f32, k: u32, n: u32) -> u32 {
    if (u > 0.0 && k > 0u) {
        return k - 1u;
    }
    return min(k, n - 1u);
}

/// Upwinded volume flux per unit length (m²/s) through x-face (i, j): 0 on the walls; on an open
/// side (P.boundary = 1) the cell outside is taken to be the cell inside (zero gradient), so the
/// upwind cell of a boundary face is always the one inside.
fn flux_x(i: u32, j: u32, s: f32) -> f32 {
    if ((i == 0u || i >= P.nx) && P.boundary == 0u) {
        return 0.0;
    }
    let u = v1b[j * (P.nx + 1u) + i];
    let up = upwind(u, i, P.nx);
    return u * eta2[j * P.nx + up] * outflow_limit(up, j, s);
}

/// Upwinded volume flux per unit length (m²/s) through y-face (i, j), as flux_x.
fn flux_y(i: u32, j: u32, s: f32) -> f32 {
    if ((j == 0u || j >= P.ny) && P.boundary == 0u) {
        return 0.0;
    }
    let u = v2b[j * P.nx + i];
    let up = upwind(u, j, P.ny);
    return u * eta2[up * P.nx + i] * outflow_limit(i, up, s);
}

/// height_volume — η ← max(η − Δt/dx·(F1[i+1] − F1[i] + F2[j+1] − F2[j]), 0) with
/// upwinded fluxes, up the thread's strip of rows: the flux through the face between two rows
/// (F2[j+1] of row j, F2[j] of row j + 1) is computed once.
@compute @workgroup_size(16, 16)
fn height_volume(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j0 = id.y * ROWS;
    if (i >= P.nx) {
        return;
    }
    let s = step_dt() / P.dx;
    var below = flux_y(i, j0, s);
    for (var j = j0; j < j0 + ROWS && j < P.ny; j++) {
        let above = flux_y(i, j + 1u, s);
        let c = j * P.nx + i;
        let net = (flux_x(i + 1u, j, s) - flux_x(i, j, s)) + (above - below);
        eta[c] = max(eta2[c] - s * net, 0.0);
        below = above;
    }
}

/// New velocity on a face from the surfaces h = η + g behind it (hl) and ahead of it (hr), with
/// the depths el, er of those two cells: slide "v ← v − Δt·a·(h_r − h_l)/dx", then the damping
/// factor keep = max(0, 1 − damping·Δt). With wet_dry (volume scheme), when the cell
/// with the higher surface is dry it exerts no pressure force and nothing flows (v = 0); this
/// also makes v = 0 between two dry cells.
fn face_velocity(vb: f32, hl: f32, hr: f32, el: f32, er: f32, dt: f32, keep: f32, wet_dry: bool) -> f32 {
    let v = (vb - dt * P.a * (hr - hl) / P.dx) * keep;
    let upper = select(er, el, hl > hr);
    return select(v, 0.0, wet_dry && upper <= DRY);
}

/// Open boundary (P.boundary = 1): the Sommerfeld radiation condition ∂v/∂t + c·∂v/∂n = 0 for
/// the normal velocity v on a boundary face, n the outward normal and c = √(a·d) the speed of
/// gravity waves over the depth d of the cell inside, discretised upwind (first order):
///   v_b ← (v_b − r·(v_b − v_in))·keep,   r = min(1, √(a·d)·Δt/dx),
/// with v_b the face's advected velocity and v_in that of the next face inwards (same
/// component, same row or column). A wave reaching the side leaves through it (water flows out
/// or in) instead of reflecting; r ≤ 1 keeps the update stable. With wet_dry (volume
/// scheme) a dry cell inside (d ≤ DRY) lets nothing through. A thread's x- and y-face on the
/// sides have the same cell inside, so r (open_rate) is computed once for both.
fn open_rate(d: f32, dt: f32) -> f32 {
    return min(1.0, sqrt(P.a * max(d, 0.0)) * dt / P.dx);
}

fn open_face(vb: f32, vin: f32, r: f32, keep: f32, shut: bool) -> f32 {
    return select((vb - r * (vb - vin)) * keep, 0.0, shut);
}

/// The faces of thread (i, j): x-face (i, j) and y-face (i, j), with advected velocities u and
/// w, both between cell (i, j) ahead (surface h, depth e) and the cell behind, (i − 1, j) (hx,
/// ex) or (i, j − 1) (hy, ey). On the box's sides (slide "boundary"): 0 with reflecting walls
/// (v·n = 0), or ou, ow (open_face of the side's face) with P.boundary = 1.
/// keep = max(0, 1 − damping·Δt).
fn store_faces(i: u32, j: u32, u: f32, w: f32, ou: f32, ow: f32, h: f32, hx: f32, hy: f32, e: f32, ex: f32, ey: f32, dt: f32, keep: f32, wet_dry: bool) {
    let open = P.boundary == 1u;
    if (i <= P.nx && j < P.ny) {
        v1[j * (P.nx + 1u) + i] = select(select(0.0, ou, open), face_velocity(u, hx, h, ex, e, dt, keep, wet_dry), i > 0u && i < P.nx);
    }
    if (i < P.nx && j <= P.ny) {
        v2[j * P.nx + i] = select(select(0.0, ow, open), face_velocity(w, hy, h, ey, e, dt, keep, wet_dry), j > 0u && j < P.ny);
    }
}

/// η after the slides height update of a cell with advected depth e2 and advected face
/// velocities l, r (x-faces on its left and right) and b, t (y-faces below and above) — slide
/// "η ← η − η·div(v)·Δt" (the slide's typo fixed), div(v) = (r − l + t − b) / dx.
fn slides_eta(e2: f32, l: f32, r: f32, b: f32, t: f32, dt: f32) -> f32 {
    let div = ((r - l) + (t - b)) / P.dx;
    return e2 - e2 * div * dt;
}

/// What a row of a strip hands to the next one (same column): the new η (e) and surface (h)
/// of cell (ir, jr), the advected v2 on the upper faces of cells (ir, jr) and (ix, jr) (t,
/// tx), which are the lower faces of the next row's cells, and on the lower face of (ir, jr)
/// (lo: the face inside the top side's, for open_face on row ny).
struct Row { e: f32, h: f32, t: f32, tx: f32, lo: f32 }

/// Row j of height_velocity_slides, given the row below p: the new η of cell (ir, jr) (written)
/// and of the cell behind it in x, (ix, jr), with ir = min(i, nx − 1), ix = max(ir, 1) − 1,
/// jr = min(j, ny − 1); then the velocities of the thread's two faces from the new η, and the
/// walls. 9 loads: v1b on the three x-faces of the two cells, v2b on their upper faces, η2 and g
/// of both (the faces and cells of the row below come from p). Where the clamped indices do
/// not give the right neighbours (i = 0: the x-face is a wall and ex is not used; i = nx and
/// j = ny: only walls are written) the values computed are not used.
fn hv_slides_row(p: Row, i: u32, j: u32, dt: f32, keep: f32) -> Row {
    let nx = P.nx;
    let w = nx + 1u;
    let ir = min(i, nx - 1u);
    let ix = max(ir, 1u) - 1u;
    let jr = min(j, P.ny - 1u);
    let c = jr * nx + ir;
    let cx = jr * nx + ix;
    let u0 = v1b[jr * w + ix];
    let u1 = v1b[jr * w + ir];
    let u2 = v1b[jr * w + ir + 1u];
    let t = v2b[(jr + 1u) * nx + ir];
    let tx = v2b[(jr + 1u) * nx + ix];
    let e2 = eta2[c];
    let e = slides_eta(e2, u1, u2, p.t, t, dt);
    let ex = slides_eta(eta2[cx], u0, u1, p.tx, tx, dt);
    let h = e + g[c];
    if (i < nx && j < P.ny) {
        eta[c] = e;
    }
    // open sides: x-face 0 (inner face 1) or nx (inner nx − 1), y-face 0 (inner 1) or ny (inner
    // ny − 1: the lower face of row ny − 1, handed up in p.lo); the depth is η2 of cell (ir, jr),
    // the cell inside each of them
    let r = open_rate(e2, dt);
    let ou = open_face(select(u1, u2, i >= nx), select(u2, u1, i >= nx), r, keep, false);
    let ow = open_face(select(p.t, t, j >= P.ny), select(t, p.lo, j >= P.ny), r, keep, false);
    store_faces(i, j, u1, p.t, ou, ow, h, ex + g[cx], p.h, e, ex, p.e, dt, keep, false);
    return Row(e, h, t, tx, p.t);
}

/// height_velocity_slides — the slides scheme's height update and velocity update fused in one
/// pass (a pass costs about 1 ms of fixed overhead on SwiftShader), up the thread's strip of
/// ROWS = 4 rows: each row computes the new η of its cell (and writes it) and of the cell behind
/// it in x (from the same eta2, v1b, v2b, so the same values), the cell below being the previous
/// row's, then slide "v1 += −Δt·a·∂h/∂x, v2 += −Δt·a·∂h/∂y" on its faces, from the new η, and
/// the boundary faces. The first row computes the cell below it, (ir, max(jr, 1) − 1), too.
@compute @workgroup_size(16, 16)
fn height_velocity_slides(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y * ROWS;
    let dt = step_dt();
    let keep = max(0.0, 1.0 - P.damping * dt);
    let nx = P.nx;
    let w = nx + 1u;
    let ir = min(i, nx - 1u);
    let ix = max(ir, 1u) - 1u;
    let jr = min(j, P.ny - 1u);
    let jy = max(jr, 1u) - 1u;
    let cy = jy * nx + ir;
    let ey = slides_eta(eta2[cy], v1b[jy * w + ir], v1b[jy * w + ir + 1u], v2b[jy * nx + ir], v2b[(jy + 1u) * nx + ir], dt);
    let b = v2b[jr * nx + ir];
    var r = Row(ey, ey + g[cy], b, v2b[jr * nx + ix], b);
    r = hv_slides_row(r, i, j, dt, keep);
    r = hv_slides_row(r, i, j + 1u, dt, keep);
    r = hv_slides_row(r, i, j + 2u, dt, keep);
    r = hv_slides_row(r, i, j + 3u, dt, keep);
    add_time(id);
}

/// velocity_volume — slide "v1 += −Δt·a·∂h/∂x, v2 += −Δt·a·∂h/∂y" on the interior faces,
/// from the new η, with the wet/dry rules, and the boundary faces, up the thread's strip: per
/// row η and g of cell (ir, jr) and of the cell behind it in x, (ix, jr), are loaded once (same
/// clamping as hv_slides_row), those of the cell below are the previous row's.
@compute @workgroup_size(16, 16)
fn velocity_volume(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j0 = id.y * ROWS;
    let dt = step_dt();
    let keep = max(0.0, 1.0 - P.damping * dt);
    let nx = P.nx;
    let ir = min(i, nx - 1u);
    let ix = max(ir, 1u) - 1u;
    let iu = min(i, nx);
    let cy = (max(min(j0, P.ny - 1u), 1u) - 1u) * nx + ir;
    var ey = eta[cy];
    var hy = ey + g[cy];
    for (var j = j0; j < j0 + ROWS; j++) {
        let jr = min(j, P.ny - 1u);
        let c = jr * nx + ir;
        let cx = jr * nx + ix;
        let jc = min(j, P.ny);
        let e = eta[c];
        let ex = eta[cx];
        let h = e + g[c];
        // the thread's faces, and the faces inside them for open_face on the sides
        let u = v1b[jr * (nx + 1u) + iu];
        let w = v2b[jc * nx + ir];
        let r = open_rate(e, dt);
        let ou = open_face(u, v1b[jr * (nx + 1u) + select(max(iu, 1u) - 1u, 1u, iu == 0u)], r, keep, e <= DRY);
        let ow = open_face(w, v2b[select(max(jc, 1u) - 1u, 1u, jc == 0u) * nx + ir], r, keep, e <= DRY);
        store_faces(i, j, u, w, ou, ow, h, ex + g[cx], hy, e, ex, ey, dt, keep, true);
        ey = e;
        hy = h;
    }
    add_time(id);
}

// --- Scheme 2 "momentum": Stelling & Duinmeijer (2003), explicit, first order -----------------
// Continuity from upwinded face fluxes q = v·η_up (volume conserved, η ≥ 0), and the velocity
// advected in momentum-conservative form: at a face, the momentum fluxes q̄·u* through the four
// sides of its control volume (q̄ the mean of the two volume fluxes there, u* the upwind
// velocity), less u times their divergence, over the mean depth h̄; so momentum is conserved
// across a bore and a dam break's shock runs at the right speed. Wet/dry: a face whose upwind
// cell (after the step) is dry carries nothing (v = 0). Three passes:
//   fluxes_momentum    eta2 ← η·β (β the outflow limit of the cell), v1b, v2b ← v1, v2
//   height_momentum    η ← max(η − Δt/dx·Σ fluxes, 0), fluxes v·eta2 of the upwind cell
//   velocity_momentum  v ← (v − Δt·advection − Δt·a·∇h)·keep from the same fluxes, the new η,
//                      and the sides (walls, or open_face from the old velocities)
// The old velocities are kept in v1b, v2b because velocity_momentum reads its neighbours'
// old velocities while it writes v1, v2.

/// A depth at most this (m) is dry for the momentum scheme: small enough for the thin front of
/// a dam break onto a dry bed to move (SWASHES's dry dam break is 5 mm deep).
const DRY_MOMENTUM: f32 = 1e-6;

/// Outflow limiter of cell (i, j) from the current velocities v1, v2 (outflow_limit reads the
/// advected ones): 1 / max(1, Δt/dx · Σ outgoing speeds).
fn outflow_limit_now(i: u32, j: u32, s: f32) -> f32 {
    let w = P.nx + 1u;
    return outflow_factor(v1[j * w + i + 1u], v1[j * w + i], v2[(j + 1u) * P.nx + i], v2[j * P.nx + i], s);
}

/// fluxes_momentum — what a cell can give, eta2 = η·β, and the old velocities into v1b, v2b.
@compute @workgroup_size(16, 16)
fn fluxes_momentum(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    if (i < P.nx && j < P.ny) {
        let c = j * P.nx + i;
        eta2[c] = eta[c] * outflow_limit_now(i, j, step_dt() / P.dx);
    }
    if (i <= P.nx && j < P.ny) {
        let k = j * (P.nx + 1u) + i;
        v1b[k] = v1[k];
    }
    if (i < P.nx && j <= P.ny) {
        let k = j * P.nx + i;
        v2b[k] = v2[k];
    }
}

/// Volume flux (m²/s) through x-face (i, j), i ≤ nx, of the momentum scheme: v1b times eta2 of
/// the upwind cell; 0 on the walls, the cell inside upwind on an open side.
fn flux_x_momentum(i: u32, j: u32) -> f32 {
    if ((i == 0u || i >= P.nx) && P.boundary == 0u) {
        return 0.0;
    }
    let u = v1b[j * (P.nx + 1u) + i];
    return u * eta2[j * P.nx + upwind(u, i, P.nx)];
}

/// Volume flux (m²/s) through y-face (i, j), j ≤ ny, as flux_x_momentum.
fn flux_y_momentum(i: u32, j: u32) -> f32 {
    if ((j == 0u || j >= P.ny) && P.boundary == 0u) {
        return 0.0;
    }
    let u = v2b[j * P.nx + i];
    return u * eta2[upwind(u, j, P.ny) * P.nx + i];
}

/// height_momentum — η ← max(η − Δt/dx·(F1[i+1] − F1[i] + F2[j+1] − F2[j]), 0); each cell
/// reads and writes only its own η, so the update is in place.
@compute @workgroup_size(16, 16)
fn height_momentum(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    if (i >= P.nx || j >= P.ny) {
        return;
    }
    let s = step_dt() / P.dx;
    let c = j * P.nx + i;
    let net = (flux_x_momentum(i + 1u, j) - flux_x_momentum(i, j)) + (flux_y_momentum(i, j + 1u) - flux_y_momentum(i, j));
    eta[c] = max(eta[c] - s * net, 0.0);
}

/// Momentum-conservative advection (u·∇)u of the velocity u of a face: qa, qb the mean volume
/// fluxes through the sides of its control volume behind and ahead of it along its direction,
/// ua, ub the upwind velocities there; qc, qd, uc, ud the same across (the corners); hbar the
/// mean depth of the face's two cells; 0 where hbar is dry.
fn momentum_advection(u: f32, qa: f32, qb: f32, ua: f32, ub: f32, qc: f32, qd: f32, uc: f32, ud: f32, hbar: f32) -> f32 {
    if (hbar <= DRY_MOMENTUM) {
        return 0.0;
    }
    let num = (qb * (ub - u) - qa * (ua - u)) + (qd * (ud - u) - qc * (uc - u));
    return num / (P.dx * hbar);
}

/// New velocity of an interior face of the momentum scheme: vb (the old velocity less the
/// advection) less Δt·a·(hr − hl)/dx, damped; 0 when the upwind cell of the new velocity is dry
/// (el, er the new depths behind and ahead).
fn momentum_face(vb: f32, hl: f32, hr: f32, el: f32, er: f32, dt: f32, keep: f32) -> f32 {
    let v = (vb - dt * P.a * (hr - hl) / P.dx) * keep;
    let up = select(er, el, v > 0.0);
    return select(v, 0.0, up <= DRY_MOMENTUM);
}

/// velocity_momentum — the x-face (i, j) and y-face (i, j) of the thread: interior faces by
/// momentum_advection and momentum_face; the sides 0 (walls) or open_face of the old velocity
/// (shut where the cell inside is dry).
@compute @workgroup_size(16, 16)
fn velocity_momentum(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    let nx = P.nx;
    let ny = P.ny;
    let w = nx + 1u;
    let dt = step_dt();
    let keep = max(0.0, 1.0 - P.damping * dt);
    let open = P.boundary == 1u;
    if (i <= nx && j < ny) {
        let k = j * w + i;
        let u = v1b[k];
        var out = 0.0;
        if (i > 0u && i < nx) {
            let qa = (flux_x_momentum(i - 1u, j) + flux_x_momentum(i, j)) * 0.5;
            let qb = (flux_x_momentum(i, j) + flux_x_momentum(i + 1u, j)) * 0.5;
            let ua = select(u, v1b[k - 1u], qa > 0.0);
            let ub = select(v1b[k + 1u], u, qb > 0.0);
            let qc = (flux_y_momentum(i - 1u, j) + flux_y_momentum(i, j)) * 0.5;
            let qd = (flux_y_momentum(i - 1u, j + 1u) + flux_y_momentum(i, j + 1u)) * 0.5;
            let uc = select(u, v1b[(max(j, 1u) - 1u) * w + i], qc > 0.0);
            let ud = select(v1b[min(j + 1u, ny - 1u) * w + i], u, qd > 0.0);
            let cl = j * nx + i - 1u;
            let el = eta[cl];
            let er = eta[cl + 1u];
            let vb = u - dt * momentum_advection(u, qa, qb, ua, ub, qc, qd, uc, ud, (el + er) * 0.5);
            out = momentum_face(vb, el + g[cl], er + g[cl + 1u], el, er, dt, keep);
        } else if (open) {
            let d = eta[j * nx + min(i, nx - 1u)];
            out = open_face(u, v1b[select(k - 1u, k + 1u, i == 0u)], open_rate(d, dt), keep, d <= DRY_MOMENTUM);
        }
        v1[k] = out;
    }
    if (i < nx && j <= ny) {
        let k = j * nx + i;
        let u = v2b[k];
        var out = 0.0;
        if (j > 0u && j < ny) {
            let qa = (flux_y_momentum(i, j - 1u) + flux_y_momentum(i, j)) * 0.5;
            let qb = (flux_y_momentum(i, j) + flux_y_momentum(i, j + 1u)) * 0.5;
            let ua = select(u, v2b[k - nx], qa > 0.0);
            let ub = select(v2b[k + nx], u, qb > 0.0);
            let qc = (flux_x_momentum(i, j - 1u) + flux_x_momentum(i, j)) * 0.5;
            let qd = (flux_x_momentum(i + 1u, j - 1u) + flux_x_momentum(i + 1u, j)) * 0.5;
            let uc = select(u, v2b[j * nx + max(i, 1u) - 1u], qc > 0.0);
            let ud = select(v2b[j * nx + min(i + 1u, nx - 1u)], u, qd > 0.0);
            let cb = (j - 1u) * nx + i;
            let eb = eta[cb];
            let et = eta[cb + nx];
            let vb = u - dt * momentum_advection(u, qa, qb, ua, ub, qc, qd, uc, ud, (eb + et) * 0.5);
            out = momentum_face(vb, eb + g[cb], et + g[cb + nx], eb, et, dt, keep);
        } else if (open) {
            let d = eta[min(j, ny - 1u) * nx + i];
            out = open_face(u, v2b[select(k - nx, k + nx, j == 0u)], open_rate(d, dt), keep, d <= DRY_MOMENTUM);
        }
        v2[k] = out;
    }
    add_time(id);
}

/// brush: adds P.brush_amount · max(0, 1 − d²/r²) to η (mode 0, keeping η ≥ 0) or to g
/// (mode 1), d the distance (m) from the cell centre to the brush centre.
@compute @workgroup_size(16, 16)
fn brush(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    if (i >= P.nx || j >= P.ny) {
        return;
    }
    let dxc = (f32(i) + 0.5) * P.dx - P.brush_x;
    let dyc = (f32(j) + 0.5) * P.dx - P.brush_y;
    let q = (dxc * dxc + dyc * dyc) / (P.brush_r * P.brush_r);
    let w = max(0.0, 1.0 - q);
    if (w <= 0.0) {
        return;
    }
    let c = j * P.nx + i;
    if (P.brush_mode == 0u) {
        eta[c] = max(eta[c] + P.brush_amount * w, 0.0);
    } else {
        g[c] = g[c] + P.brush_amount * w;
    }
}
