// OpenCL C port of web/src/demos/shallow_water/copy.wgsl: dst[k] = src[k] over float4, the
// bandwidth yardstick of the shallow-water benchmark on PoCL. Arguments: 0 src, 1 dst.
__kernel void copy(__global const float4* src, __global float4* dst) {
    const size_t k = get_global_id(0);
    dst[k] = src[k];
}
