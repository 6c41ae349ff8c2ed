// OpenCL C port of web/src/demos/shallow_water/stats.wgsl: volume, max |v|, max depth, CFL
// number and auto time step, in two passes (same names and argument order as the WGSL).
//   0 P  1 eta  2 v1  3 v2  4 partial (T x 5 floats)  5 stats (8 floats, layout in the WGSL)
// Launch stats_partial with local size 64 and T = min(16384, ceil(n/64)*64) work items
// (n = max(v1, v2 count)), each writing its own record; stats_final with one group of 256.
// Params and the constants below are declared in web/src/demos/shallow_water/kernels.json
// (validation/common/test_kernel_ports.py compares them).

#pragma OPENCL FP_CONTRACT OFF

typedef struct {
    uint nx;
    uint ny;
    uint scheme;
    uint auto_dt;
    float dx;
    float dt;
    float a;
    float damping;
    float cfl;
    float level;
    uint brush_mode;
    uint boundary;     // 0 walls, 1 open (water.cl)
    float brush_x;
    float brush_y;
    float brush_r;
    float brush_amount;
} Params;

#define WG 256u
#define WG1 64u
#define MAXT 16384u
#define REC 5u
#define BIG 3.0e38f

typedef __constant const Params* PP;

static uint threads(PP P) {
    const uint n = max((P->nx + 1u) * P->ny, P->nx * (P->ny + 1u));
    return min(MAXT, (n + WG1 - 1u) / WG1 * WG1);
}

static bool non_finite(float x) {
    return (as_uint(x) & 0x7f800000u) == 0x7f800000u;
}

static void reduce_shared(uint t, __local float* s_sum, __local float* s_vmax, __local float* s_hmax,
                          __local float* s_hmin, __local float* s_bad) {
    for (uint s = WG / 2u; s > 0u; s /= 2u) {
        barrier(CLK_LOCAL_MEM_FENCE);
        if (t < s) {
            s_sum[t] = s_sum[t] + s_sum[t + s];
            s_vmax[t] = fmax(s_vmax[t], s_vmax[t + s]);
            s_hmax[t] = fmax(s_hmax[t], s_hmax[t + s]);
            s_hmin[t] = fmin(s_hmin[t], s_hmin[t + s]);
            s_bad[t] = s_bad[t] + s_bad[t + s];
        }
    }
    barrier(CLK_LOCAL_MEM_FENCE);
}

__kernel void stats_partial(PP P, __global const float* eta, __global const float* v1, __global const float* v2,
                   __global float* partial) {
    const uint i = get_global_id(0);
    const uint stride = threads(P);
    const uint cells = P->nx * P->ny;
    const uint n1 = (P->nx + 1u) * P->ny;
    const uint n2 = P->nx * (P->ny + 1u);
    float sum = 0.0f, vmax = 0.0f, hmax = 0.0f, hmin = BIG, bad = 0.0f;
    for (uint k = i; k < cells; k += stride) {
        const float e = eta[k];
        if (non_finite(e)) {
            bad += 1.0f;
        } else {
            sum += e;
            hmax = fmax(hmax, e);
            hmin = fmin(hmin, e);
        }
    }
    for (uint k = i; k < n1; k += stride) {
        const float u = v1[k];
        if (non_finite(u)) bad += 1.0f; else vmax = fmax(vmax, fabs(u));
    }
    for (uint k = i; k < n2; k += stride) {
        const float u = v2[k];
        if (non_finite(u)) bad += 1.0f; else vmax = fmax(vmax, fabs(u));
    }
    const uint r = i * REC;
    partial[r] = sum;
    partial[r + 1u] = vmax;
    partial[r + 2u] = hmax;
    partial[r + 3u] = hmin;
    partial[r + 4u] = bad;
}

__kernel void stats_final(PP P, __global const float* partial, __global float* stats) {
    __local float s_sum[256], s_vmax[256], s_hmax[256], s_hmin[256], s_bad[256];
    const uint t = get_local_id(0);
    const uint nt = threads(P);
    float sum = 0.0f, vmax = 0.0f, hmax = 0.0f, hmin = BIG, bad = 0.0f;
    for (uint k = t; k < nt; k += WG) {
        const uint r = k * REC;
        sum += partial[r];
        vmax = fmax(vmax, partial[r + 1u]);
        hmax = fmax(hmax, partial[r + 2u]);
        hmin = fmin(hmin, partial[r + 3u]);
        bad += partial[r + 4u];
    }
    s_sum[t] = sum;
    s_vmax[t] = vmax;
    s_hmax[t] = hmax;
    s_hmin[t] = hmin;
    s_bad[t] = bad;
    reduce_shared(t, s_sum, s_vmax, s_hmax, s_hmin, s_bad);
    if (t == 0u) {
        const float vmax = s_vmax[0];
        const float hmax = s_hmax[0];
        // slide "CFL": dt <= C dx / (|v|max + sqrt(a hmax)); P->dt is the largest step allowed
        const float speed = vmax + sqrt(P->a * hmax);
        float dt = P->dt;
        if (speed > 0.0f) dt = fmin(P->dt, P->cfl * P->dx / speed);
        const float used = P->auto_dt != 0u ? dt : P->dt;
        stats[0] = s_sum[0] * P->dx * P->dx;
        stats[1] = vmax;
        stats[2] = hmax;
        stats[3] = used * speed / P->dx;
        stats[4] = dt;
        stats[5] = s_bad[0];
        stats[6] = s_hmin[0];
    }
}
