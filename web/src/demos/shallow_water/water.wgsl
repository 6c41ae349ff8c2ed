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
// One step is three passes (the host dispatches them in this order), one entry point per
// scheme so that no kernel carries the other scheme's code (SwiftShader, a CPU, runs both sides
// of a branch whenever it cannot prove the branch uniform):
//   [stats_partial, stats_final]  auto dt only: dt = C·dx/(|v|max + √(a·hmax))  (stats.wgsl)
//   advect_*    semi-Lagrangian advection of v1, v2 (and η for "course")  → eta2, v1b, v2b
//   height_*    η update from the advected fields                         → eta
//   velocity_*  v update from the pressure gradient −a ∇h, and the reflecting walls
//               (v1 = 0 on x = 0, L_x; v2 = 0 on y = 0, L_y)               → v1, v2
// Scheme 0 "course" is the slides' pseudo-code (with its typos fixed); scheme 1
// "conservative" updates η from upwinded face fluxes (volume conserved, η ≥ 0) and applies
// the wet/dry rules on the faces.
//
// kernels-cl/shallow_water/water.cl is the OpenCL twin (same names, same argument order);
// validation/water.py holds the numpy reference. All evaluate the same f32 expressions in the
// same order. Storage is scalar f32 arrays only (no vec3 in storage).

struct Params {
    nx: u32,           // cells along x
    ny: u32,           // cells along y
    scheme: u32,       // 0 course, 1 conservative
    auto_dt: u32,      // 1: dt = stats[S_DT] (computed by stats_final), 0: dt = P.dt
    dx: f32,           // cell size (m)
    dt: f32,           // time step (s); with auto_dt, the largest step allowed
    a: f32,            // gravity a (m/s²)
    damping: f32,      // velocity damping (1/s): v ← v · max(0, 1 − damping·dt)
    cfl: f32,          // Courant number C of the auto dt
    level: f32,        // water surface (m) that `init` fills to
    brush_mode: u32,   // 0 water (η), 1 terrain (g)
    _pad: u32,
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
@group(0) @binding(8) var<storage, read> stats: array<f32>;

/// Index of the auto time step in `stats` (see stats.wgsl).
const S_DT: u32 = 4u;
/// A cell with η at most this (m) is dry (conservative scheme).
const DRY: f32 = 1e-4;
// The grid kernels run in workgroups of 8 × 8 invocations (chosen by measurement on SwiftShader,
// see docs/benchmarks.md "Shallow water"; written as literals: wgpu 30 does not find the entry
// points of a module whose @workgroup_size names constants). The hosts (sim.ts WG_X/WG_Y,
// runner.rs, water.py WG2) dispatch ⌈(nx+1)/8⌉ × ⌈(ny+1)/8⌉ workgroups.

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

/// Lower sample index and fraction of a coordinate u on samples 0..m−1 (clamped to the grid).
fn cell_of(u: f32, m: u32) -> vec2<f32> {
    let uc = clamp(u, 0.0, f32(m - 1u));
    let i0 = min(floor(uc), f32(m - 2u));
    return vec2<f32>(i0, uc - i0);
}

/// η at grid position p (in cells, origin at the grid corner), bilinear, clamped.
fn sample_eta(p: vec2<f32>) -> f32 {
    let cx = cell_of(p.x - 0.5, P.nx);
    let cy = cell_of(p.y - 0.5, P.ny);
    let k = u32(cy.x) * P.nx + u32(cx.x);
    let bottom = lerp1(eta[k], eta[k + 1u], cx.y);
    let top = lerp1(eta[k + P.nx], eta[k + P.nx + 1u], cx.y);
    return lerp1(bottom, top, cy.y);
}

/// v1 at grid position p, bilinear on the x-faces, clamped.
fn sample_v1(p: vec2<f32>) -> f32 {
    let w = P.nx + 1u;
    let cx = cell_of(p.x, w);
    let cy = cell_of(p.y - 0.5, P.ny);
    let k = u32(cy.x) * w + u32(cx.x);
    let bottom = lerp1(v1[k], v1[k + 1u], cx.y);
    let top = lerp1(v1[k + w], v1[k + w + 1u], cx.y);
    return lerp1(bottom, top, cy.y);
}

/// v2 at grid position p, bilinear on the y-faces, clamped.
fn sample_v2(p: vec2<f32>) -> f32 {
    let cx = cell_of(p.x - 0.5, P.nx);
    let cy = cell_of(p.y, P.ny + 1u);
    let k = u32(cy.x) * P.nx + u32(cx.x);
    let bottom = lerp1(v2[k], v2[k + 1u], cx.y);
    let top = lerp1(v2[k + P.nx], v2[k + P.nx + 1u], cx.y);
    return lerp1(bottom, top, cy.y);
}

/// init: still water up to the surface P.level, η = max(level − g, 0), v = 0.
@compute @workgroup_size(8, 8)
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

/// Advected x velocity of x-face (i, j) — slide "advect(v1)": v1 at the point p − s·v(p), p the
/// face centre, s = Δt/dx. At p itself v1 is the face's own value and v2 the bilinear mean of
/// its four neighbours (what sample_v1 and sample_v2 return there, without the interpolation
/// that has weights 0 and 1).
fn advect_v1(i: u32, j: u32, s: f32) -> f32 {
    let p = vec2<f32>(f32(i), f32(j) + 0.5);
    let u = v1[j * (P.nx + 1u) + i];
    return sample_v1(vec2<f32>(p.x - s * u, p.y - s * sample_v2(p)));
}

/// Advected y velocity of y-face (i, j) — slide "advect(v2)", as advect_v1.
fn advect_v2(i: u32, j: u32, s: f32) -> f32 {
    let p = vec2<f32>(f32(i) + 0.5, f32(j));
    let u = v2[j * P.nx + i];
    return sample_v2(vec2<f32>(p.x - s * sample_v1(p), p.y - s * u));
}

/// advect_course — slide "advect(η), advect(v1), advect(v2)": q_b(x) = q(x − Δt·v(x)),
/// bilinear, all three fields in one pass. At a cell centre v1 and v2 are the means of the two
/// faces on either side.
@compute @workgroup_size(8, 8)
fn advect_course(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    let s = step_dt() / P.dx;
    if (i <= P.nx && j < P.ny) {
        v1b[j * (P.nx + 1u) + i] = advect_v1(i, j, s);
    }
    if (i < P.nx && j <= P.ny) {
        v2b[j * P.nx + i] = advect_v2(i, j, s);
    }
    if (i < P.nx && j < P.ny) {
        let f = j * (P.nx + 1u) + i;
        let u = lerp1(v1[f], v1[f + 1u], 0.5);
        let c = j * P.nx + i;
        let v = lerp1(v2[c], v2[c + P.nx], 0.5);
        eta2[c] = sample_eta(vec2<f32>(f32(i) + 0.5 - s * u, f32(j) + 0.5 - s * v));
    }
}

/// advect_conservative — advects v only and copies η (its fluxes move the water).
@compute @workgroup_size(8, 8)
fn advect_conservative(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    let s = step_dt() / P.dx;
    if (i <= P.nx && j < P.ny) {
        v1b[j * (P.nx + 1u) + i] = advect_v1(i, j, s);
    }
    if (i < P.nx && j <= P.ny) {
        v2b[j * P.nx + i] = advect_v2(i, j, s);
    }
    if (i < P.nx && j < P.ny) {
        let c = j * P.nx + i;
        eta2[c] = eta[c];
    }
}

/// Outflow limiter of cell (i, j) (conservative scheme): 1 / max(1, Δt/dx · Σ outgoing speeds),
/// so that the cell never sends out more water than it holds.
fn outflow_limit(i: u32, j: u32, s: f32) -> f32 {
    let w = P.nx + 1u;
    let out_speed = max(v1b[j * w + i + 1u], 0.0) + max(-v1b[j * w + i], 0.0)
        + max(v2b[(j + 1u) * P.nx + i], 0.0) + max(-v2b[j * P.nx + i], 0.0);
    let o = s * out_speed;
    if (o > 1.0) {
        return 1.0 / o;
    }
    return 1.0;
}

/// Upwinded volume flux per unit length (m²/s) through x-face (i, j), 0 on the walls.
fn flux_x(i: u32, j: u32, s: f32) -> f32 {
    if (i == 0u || i >= P.nx) {
        return 0.0;
    }
    let u = v1b[j * (P.nx + 1u) + i];
    var up = i;           // upwind cell: (i − 1, j) when u > 0, else (i, j)
    if (u > 0.0) {
        up = i - 1u;
    }
    return u * eta2[j * P.nx + up] * outflow_limit(up, j, s);
}

/// Upwinded volume flux per unit length (m²/s) through y-face (i, j), 0 on the walls.
fn flux_y(i: u32, j: u32, s: f32) -> f32 {
    if (j == 0u || j >= P.ny) {
        return 0.0;
    }
    let u = v2b[j * P.nx + i];
    var up = j;
    if (u > 0.0) {
        up = j - 1u;
    }
    return u * eta2[up * P.nx + i] * outflow_limit(i, up, s);
}

/// height_course — slide "η ← η − η·div(v)·Δt" (the slide's typo fixed), with
/// div(v) = (v1[i+1] − v1[i] + v2[j+1] − v2[j]) / dx.
@compute @workgroup_size(8, 8)
fn height_course(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    if (i >= P.nx || j >= P.ny) {
        return;
    }
    let dt = step_dt();
    let c = j * P.nx + i;
    let w = P.nx + 1u;
    let div = ((v1b[j * w + i + 1u] - v1b[j * w + i]) + (v2b[(j + 1u) * P.nx + i] - v2b[j * P.nx + i])) / P.dx;
    eta[c] = eta2[c] - eta2[c] * div * dt;
}

/// height_conservative — η ← max(η − Δt/dx·(F1[i+1] − F1[i] + F2[j+1] − F2[j]), 0) with
/// upwinded fluxes.
@compute @workgroup_size(8, 8)
fn height_conservative(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    if (i >= P.nx || j >= P.ny) {
        return;
    }
    let s = step_dt() / P.dx;
    let c = j * P.nx + i;
    let net = (flux_x(i + 1u, j, s) - flux_x(i, j, s)) + (flux_y(i, j + 1u, s) - flux_y(i, j, s));
    eta[c] = max(eta2[c] - s * net, 0.0);
}

/// New velocity on a face between cells l (behind) and r (ahead): slide
/// "v ← v − Δt·a·(h_r − h_l)/dx", then damping.
fn face_velocity(vb: f32, l: u32, r: u32, dt: f32) -> f32 {
    let hl = eta[l] + g[l];
    let hr = eta[r] + g[r];
    let v = vb - dt * P.a * (hr - hl) / P.dx;
    return v * max(0.0, 1.0 - P.damping * dt);
}

/// face_velocity with the wet/dry rules of the conservative scheme: when the cell with the
/// higher surface is dry, it exerts no pressure force and nothing flows (v = 0); this also
/// makes v = 0 between two dry cells.
fn face_velocity_wet_dry(vb: f32, l: u32, r: u32, dt: f32) -> f32 {
    var upper = r;
    if (eta[l] + g[l] > eta[r] + g[r]) {
        upper = l;
    }
    if (eta[upper] <= DRY) {
        return 0.0;
    }
    return face_velocity(vb, l, r, dt);
}

/// velocity_course — slide "v1 += −Δt·a·∂h/∂x, v2 += −Δt·a·∂h/∂y" on the interior faces, from
/// the new η; slide "boundary": reflecting walls, v·n = 0 on the faces of the box's sides.
@compute @workgroup_size(8, 8)
fn velocity_course(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    let dt = step_dt();
    if (i <= P.nx && j < P.ny) {
        let f = j * (P.nx + 1u) + i;
        var v = 0.0;
        if (i > 0u && i < P.nx) {
            v = face_velocity(v1b[f], j * P.nx + i - 1u, j * P.nx + i, dt);
        }
        v1[f] = v;
    }
    if (i < P.nx && j <= P.ny) {
        let f = j * P.nx + i;
        var v = 0.0;
        if (j > 0u && j < P.ny) {
            v = face_velocity(v2b[f], (j - 1u) * P.nx + i, j * P.nx + i, dt);
        }
        v2[f] = v;
    }
}

/// velocity_conservative — velocity_course with the wet/dry rules.
@compute @workgroup_size(8, 8)
fn velocity_conservative(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let j = id.y;
    let dt = step_dt();
    if (i <= P.nx && j < P.ny) {
        let f = j * (P.nx + 1u) + i;
        var v = 0.0;
        if (i > 0u && i < P.nx) {
            v = face_velocity_wet_dry(v1b[f], j * P.nx + i - 1u, j * P.nx + i, dt);
        }
        v1[f] = v;
    }
    if (i < P.nx && j <= P.ny) {
        let f = j * P.nx + i;
        var v = 0.0;
        if (j > 0u && j < P.ny) {
            v = face_velocity_wet_dry(v2b[f], (j - 1u) * P.nx + i, j * P.nx + i, dt);
        }
        v2[f] = v;
    }
}

/// brush: adds P.brush_amount · max(0, 1 − d²/r²) to η (mode 0, keeping η ≥ 0) or to g
/// (mode 1), d the distance (m) from the cell centre to the brush centre.
@compute @workgroup_size(8, 8)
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
