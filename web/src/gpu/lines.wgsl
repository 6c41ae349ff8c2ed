// Unlit line segments (line-list topology, one pixel wide), one sRGB rgba colour per vertex.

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

struct LineOut {
  @builtin(position) clip: vec4f,
  @location(0) color: vec4f,
}

@vertex
fn vs_line(@location(0) pos: vec3f, @location(1) color: vec4f) -> LineOut {
  var out: LineOut;
  out.clip = frame.view_proj * vec4f(pos, 1.0);
  out.color = color;
  return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4f {
  return vec4f(to_target(srgb_to_linear(in.color.rgb)), in.color.a);
}
