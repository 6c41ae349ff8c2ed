// A straightforward OpenCL port of the slides' step (slides 35-49: advect eta, v1, v2
// semi-Lagrangian and bilinear; eta <- eta - eta div(v) dt; v <- v - dt a grad h; reflecting
// walls), written for validation/shallow_water/interleave.py as a comparison point for
// kernels-cl/shallow_water/water.cl: one kernel per field and update, each launched over exactly
// the cells or faces it writes (no rounding up to a work-group size, so no bounds tests), the
// OpenCL builtins as they come, no shared stencil, no strips. Fixed dt, walls, no damping. The
// float expressions are those of step_numpy in water.py, in the same order, so its results are
// the same as the project's kernels (interleave.py compares them).
// Layout as water.cl: eta [j*nx + i], v1 [j*(nx+1) + i], v2 [j*nx + i].

#pragma OPENCL FP_CONTRACT OFF

// Bilinear sample of q (rows of w values, h rows) at sample coordinates (x, y), clamped.
static float bilinear(__global const float* q, int w, int h, float x, float y) {
    const float xc = clamp(x, 0.0f, (float)(w - 1)), yc = clamp(y, 0.0f, (float)(h - 1));
    const float x0 = fmin(floor(xc), (float)(w - 2)), y0 = fmin(floor(yc), (float)(h - 2));
    const float fx = xc - x0, fy = yc - y0;
    const int k = (int)y0 * w + (int)x0;
    const float bottom = (1.0f - fx) * q[k] + fx * q[k + 1];
    const float top = (1.0f - fx) * q[k + w] + fx * q[k + w + 1];
    return (1.0f - fy) * bottom + fy * top;
}

// eta2 = eta at the backtraced cell centre (nx x ny work items).
__kernel void advect_eta(int nx, int ny, float s, __global const float* eta, __global const float* v1,
                         __global const float* v2, __global float* eta2) {
    const int i = get_global_id(0), j = get_global_id(1);
    const float u = 0.5f * v1[j * (nx + 1) + i] + 0.5f * v1[j * (nx + 1) + i + 1];
    const float v = 0.5f * v2[j * nx + i] + 0.5f * v2[(j + 1) * nx + i];
    const float x = (float)i + 0.5f - s * u - 0.5f, y = (float)j + 0.5f - s * v - 0.5f;
    eta2[j * nx + i] = bilinear(eta, nx, ny, x, y);
}

// v1b = v1 at the backtraced x-face centre ((nx+1) x ny work items); v2 there is the bilinear
// mean of its four neighbours.
__kernel void advect_v1(int nx, int ny, float s, __global const float* v1, __global const float* v2,
                        __global float* v1b) {
    const int i = get_global_id(0), j = get_global_id(1);
    const float py = (float)j + 0.5f;
    const float vv = bilinear(v2, nx, ny + 1, (float)i - 0.5f, py);
    const float u = v1[j * (nx + 1) + i];
    v1b[j * (nx + 1) + i] = bilinear(v1, nx + 1, ny, (float)i - s * u, py - s * vv - 0.5f);
}

// v2b = v2 at the backtraced y-face centre (nx x (ny+1) work items).
__kernel void advect_v2(int nx, int ny, float s, __global const float* v1, __global const float* v2,
                        __global float* v2b) {
    const int i = get_global_id(0), j = get_global_id(1);
    const float px = (float)i + 0.5f;
    const float uu = bilinear(v1, nx + 1, ny, px, (float)j - 0.5f);
    const float w = v2[j * nx + i];
    v2b[j * nx + i] = bilinear(v2, nx, ny + 1, px - s * uu - 0.5f, (float)j - s * w);
}

// eta = eta2 - eta2 div(v) dt (nx x ny work items).
__kernel void height(int nx, float dx, float dt, __global const float* eta2, __global const float* v1b,
                     __global const float* v2b, __global float* eta) {
    const int i = get_global_id(0), j = get_global_id(1);
    const float div = ((v1b[j * (nx + 1) + i + 1] - v1b[j * (nx + 1) + i]) + (v2b[(j + 1) * nx + i] - v2b[j * nx + i])) / dx;
    const float e2 = eta2[j * nx + i];
    eta[j * nx + i] = e2 - e2 * div * dt;
}

// v1 = v1b - dt a (h_r - h_l) / dx on the x-faces, 0 on the walls ((nx+1) x ny work items).
__kernel void velocity_v1(int nx, float dx, float dt, float a, __global const float* g, __global const float* eta,
                          __global const float* v1b, __global float* v1) {
    const int i = get_global_id(0), j = get_global_id(1);
    float v = 0.0f;
    if (i > 0 && i < nx) {
        const float hl = eta[j * nx + i - 1] + g[j * nx + i - 1], hr = eta[j * nx + i] + g[j * nx + i];
        v = (v1b[j * (nx + 1) + i] - dt * a * (hr - hl) / dx);
    }
    v1[j * (nx + 1) + i] = v;
}

// v2 likewise on the y-faces (nx x (ny+1) work items).
__kernel void velocity_v2(int nx, int ny, float dx, float dt, float a, __global const float* g,
                          __global const float* eta, __global const float* v2b, __global float* v2) {
    const int i = get_global_id(0), j = get_global_id(1);
    float v = 0.0f;
    if (j > 0 && j < ny) {
        const float hb = eta[(j - 1) * nx + i] + g[(j - 1) * nx + i], ht = eta[j * nx + i] + g[j * nx + i];
        v = (v2b[j * nx + i] - dt * a * (ht - hb) / dx);
    }
    v2[j * nx + i] = v;
}
