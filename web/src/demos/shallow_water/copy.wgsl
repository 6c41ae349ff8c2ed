// Copy kernel: the bandwidth yardstick of the shallow-water benchmark. dst[k] = src[k] over
// vec4 elements; read + write bytes per second measured on the same device as the solver.
// kernels-cl/shallow_water/copy.cl is its OpenCL twin.

@group(0) @binding(0) var<storage, read> src: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> dst: array<vec4<f32>>;

@compute @workgroup_size(256)
fn copy(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) n: vec3<u32>) {
    let k = id.y * n.x * 256u + id.x;
    if (k < arrayLength(&src)) {
        dst[k] = src[k];
    }
}
