// GPU reductions of the shallow-water chapter: volume, max |v|, max depth, CFL number and the
// auto time step dt = C·dx/(|v|max + √(a·hmax)) (slide "CFL condition").
//
// Two passes. stats_partial: T = min(16384, ⌈n/64⌉·64) threads in workgroups of 64 (n = the
// larger face count); each thread walks the fields with a grid stride and writes its own
// record of 5 partial values (no workgroup barrier: a CPU WebGPU such as SwiftShader pays
// dearly for barriers in many workgroups). stats_final: one workgroup of 256 threads, each
// folding T/256 records, then a shared-memory tree, writes `stats`:
//   stats[0] volume Σ η dx² (m³)          stats[1] max over faces of |v1|, |v2| (m/s)
//   stats[2] max depth max η (m)          stats[3] CFL number Δt·(|v|max + √(a·hmax))/dx
//   stats[4] auto time step (s)           stats[5] number of non-finite values in η, v1, v2
//   stats[6] min depth min η (m)          stats[7] simulated time Σ dt (s), left alone here: the
//                                         last pass of each step adds its dt (water.wgsl add_time)
// The layout of Params is that of water.wgsl, declared in kernels.json (as are this file's
// bindings, constants and workgroup sizes; core-rs/tests/shallow_water/interface.rs checks them).
// kernels-cl/shallow_water/stats.cl is the twin.

struct Params {
    nx: u32,
    ny: u32,
    scheme: u32,
    auto_dt: u32,
    dx: f32,
    dt: f32,
    a: f32,
    damping: f32,
    cfl: f32,
    level: f32,
    brush_mode: u32,
    boundary: u32,     // 0 walls, 1 open (water.wgsl)
    brush_x: f32,
    brush_y: f32,
    brush_r: f32,
    brush_amount: f32,
}

@group(0) @binding(0) var<uniform> P: Params;
@group(0) @binding(1) var<storage, read> eta: array<f32>;
@group(0) @binding(2) var<storage, read> v1: array<f32>;
@group(0) @binding(3) var<storage, read> v2: array<f32>;
@group(0) @binding(4) var<storage, read_write> partial: array<f32>;
@group(0) @binding(5) var<storage, read_write> stats: array<f32>;

/// Workgroup of stats_final (and of the shared-memory tree).
const WG: u32 = 256u;
/// Workgroup of stats_partial and the most threads it runs (records in `partial`).
const WG1: u32 = 64u;
const MAXT: u32 = 16384u;
/// Values per partial record: Σ η, max |v|, max η, min η, non-finite count.
const REC: u32 = 5u;
/// A huge finite value that starts a min.
const BIG: f32 = 3.0e38;

var<workgroup> s_sum: array<f32, 256>;
var<workgroup> s_vmax: array<f32, 256>;
var<workgroup> s_hmax: array<f32, 256>;
var<workgroup> s_hmin: array<f32, 256>;
var<workgroup> s_bad: array<f32, 256>;

/// Whether x is inf or NaN, from its bits (WGSL may assume that floats are finite).
fn non_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

/// Threads of stats_partial (a multiple of WG1): one per value, at most MAXT.
fn threads() -> u32 {
    let n = max((P.nx + 1u) * P.ny, P.nx * (P.ny + 1u));
    return min(MAXT, (n + WG1 - 1u) / WG1 * WG1);
}

/// Shared-memory tree reduction of the five accumulators (all threads of the group call it).
fn reduce_shared(t: u32) {
    for (var s = WG / 2u; s > 0u; s = s / 2u) {
        workgroupBarrier();
        if (t < s) {
            s_sum[t] = s_sum[t] + s_sum[t + s];
            s_vmax[t] = max(s_vmax[t], s_vmax[t + s]);
            s_hmax[t] = max(s_hmax[t], s_hmax[t + s]);
            s_hmin[t] = min(s_hmin[t], s_hmin[t + s]);
            s_bad[t] = s_bad[t] + s_bad[t + s];
        }
    }
    workgroupBarrier();
}

@compute @workgroup_size(64)
fn stats_partial(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    let stride = threads();
    let cells = P.nx * P.ny;
    let n1 = (P.nx + 1u) * P.ny;
    let n2 = P.nx * (P.ny + 1u);
    var sum = 0.0;
    var vmax = 0.0;
    var hmax = 0.0;
    var hmin = BIG;
    var bad = 0.0;
    for (var k = i; k < cells; k += stride) {
        let e = eta[k];
        if (non_finite(e)) {
            bad += 1.0;
        } else {
            sum += e;
            hmax = max(hmax, e);
            hmin = min(hmin, e);
        }
    }
    for (var k = i; k < n1; k += stride) {
        let u = v1[k];
        if (non_finite(u)) {
            bad += 1.0;
        } else {
            vmax = max(vmax, abs(u));
        }
    }
    for (var k = i; k < n2; k += stride) {
        let u = v2[k];
        if (non_finite(u)) {
            bad += 1.0;
        } else {
            vmax = max(vmax, abs(u));
        }
    }
    let r = i * REC;
    partial[r] = sum;
    partial[r + 1u] = vmax;
    partial[r + 2u] = hmax;
    partial[r + 3u] = hmin;
    partial[r + 4u] = bad;
}

@compute @workgroup_size(256)
fn stats_final(@builtin(local_invocation_id) lid: vec3<u32>) {
    let t = lid.x;
    let nt = threads();
    var sum = 0.0;
    var vmax = 0.0;
    var hmax = 0.0;
    var hmin = BIG;
    var bad = 0.0;
    for (var k = t; k < nt; k += WG) {
        let r = k * REC;
        sum += partial[r];
        vmax = max(vmax, partial[r + 1u]);
        hmax = max(hmax, partial[r + 2u]);
        hmin = min(hmin, partial[r + 3u]);
        bad += partial[r + 4u];
    }
    s_sum[t] = sum;
    s_vmax[t] = vmax;
    s_hmax[t] = hmax;
    s_hmin[t] = hmin;
    s_bad[t] = bad;
    reduce_shared(t);
    if (t == 0u) {
        let vmax = s_vmax[0];
        let hmax = s_hmax[0];
        // slide "CFL": Δt ≤ C·dx/(|v|max + √(a·hmax)); P.dt is the largest step allowed
        let speed = vmax + sqrt(P.a * hmax);
        var dt = P.dt;
        if (speed > 0.0) {
            dt = min(P.dt, P.cfl * P.dx / speed);
        }
        var used = P.dt;
        if (P.auto_dt != 0u) {
            used = dt;
        }
        stats[0] = s_sum[0] * P.dx * P.dx;
        stats[1] = vmax;
        stats[2] = hmax;
        stats[3] = used * speed / P.dx;
        stats[4] = dt;
        stats[5] = s_bad[0];
        stats[6] = s_hmin[0];
    }
}
