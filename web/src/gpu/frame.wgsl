// Shared by every render pipeline: included by the other shaders of this folder with the line
// `// #include frame.wgsl` (resolved by `withIncludes` in wgsl.ts, and by core-rs/tests/wgsl_validate.rs).

// Per-frame values shared by every pipeline; the layout mirrors `writeFrame` in renderer.ts.
struct Frame {
  view_proj: mat4x4f,
  eye: vec4f,            // xyz: eye position (m)
  light_dir: vec4f,      // xyz: unit vector toward the light
  light_color: vec4f,    // rgb: directional light, linear
  sky: vec4f,            // rgb: ambient light from above, linear
  ground_ambient: vec4f, // rgb: ambient light from below, linear
  ground: vec4f,         // x: ground side (m), y: ground height (m), z: grid step (m)
  output: vec4f,         // x: 1 if the shader applies the sRGB curve (target is not an -srgb format)
}

@group(0) @binding(0) var<uniform> frame: Frame;

fn srgb_to_linear(c: vec3f) -> vec3f {
  let lo = c / 12.92;
  let hi = pow((c + 0.055) / 1.055, vec3f(2.4));
  return select(hi, lo, c <= vec3f(0.04045));
}

// Linear light -> the value to write: sRGB-encoded unless the target format encodes itself.
fn to_target(c: vec3f) -> vec3f {
  let x = clamp(c, vec3f(0.0), vec3f(1.0));
  let lo = x * 12.92;
  let hi = 1.055 * pow(x, vec3f(1.0 / 2.4)) - 0.055;
  return select(x, select(hi, lo, x <= vec3f(0.0031308)), frame.output.x > 0.5);
}

// Hemispheric ambient + Lambert diffuse + Blinn-Phong specular (ks · (n·h)^shininess).
fn shade(albedo: vec3f, n: vec3f, p: vec3f, shininess: f32, ks: f32) -> vec3f {
  let l = frame.light_dir.xyz;
  let v = normalize(frame.eye.xyz - p);
  let h = normalize(l + v);
  let ndl = max(dot(n, l), 0.0);
  let ambient = mix(frame.ground_ambient.rgb, frame.sky.rgb, 0.5 + 0.5 * n.y);
  let spec = ks * pow(max(dot(n, h), 1e-4), shininess) * select(0.0, 1.0, ndl > 0.0);
  return albedo * (ambient + frame.light_color.rgb * ndl) + frame.light_color.rgb * spec;
}
