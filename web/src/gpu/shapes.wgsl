// Instanced lit shapes. Spheres and capsules share one unit-capsule mesh (a sphere is a capsule
// with a = b); boxes use a unit cube. Colours arrive in sRGB and are lit in linear light;
// `to_target` applies the sRGB curve when the canvas format does not.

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

struct LitOut {
  @builtin(position) clip: vec4f,
  @location(0) world: vec3f,
  @location(1) normal: vec3f,
  @location(2) color: vec4f,
}

// local.xyz: point on the unit sphere, local.w: 0 at endpoint a, 1 at endpoint b.
// Instance: a_r = (a, radius), b = (b, unused), color = sRGB rgba.
@vertex
fn vs_capsule(
  @location(0) local: vec4f,
  @location(1) a_r: vec4f,
  @location(2) b: vec4f,
  @location(3) color: vec4f,
) -> LitOut {
  // Right-handed frame (ex, ey, ez) with ey along the axis a -> b, so winding is kept.
  let axis = b.xyz - a_r.xyz;
  let len = length(axis);
  var ey = vec3f(0.0, 1.0, 0.0);
  if (len > 1e-7) {
    ey = axis / len;
  }
  var helper = vec3f(1.0, 0.0, 0.0);
  if (abs(ey.x) > 0.9) {
    helper = vec3f(0.0, 0.0, 1.0);
  }
  let ez = normalize(cross(helper, ey));
  let ex = cross(ey, ez);
  let n = local.x * ex + local.y * ey + local.z * ez;
  let world = mix(a_r.xyz, b.xyz, local.w) + a_r.w * n;
  var out: LitOut;
  out.clip = frame.view_proj * vec4f(world, 1.0);
  out.world = world;
  out.normal = n;
  out.color = color;
  return out;
}

// Unit cube vertex (position, normal); instance: centre, half extents (m), sRGB colour.
@vertex
fn vs_box(
  @location(0) pos: vec3f,
  @location(1) normal: vec3f,
  @location(2) center: vec4f,
  @location(3) half_size: vec4f,
  @location(4) color: vec4f,
) -> LitOut {
  let world = center.xyz + pos * half_size.xyz;
  var out: LitOut;
  out.clip = frame.view_proj * vec4f(world, 1.0);
  out.world = world;
  out.normal = normal; // axis-aligned scaling keeps face normals
  out.color = color;
  return out;
}

@fragment
fn fs_lit(in: LitOut) -> @location(0) vec4f {
  let n = normalize(in.normal);
  return vec4f(to_target(shade(srgb_to_linear(in.color.rgb), n, in.world, 48.0, 0.25)), 1.0);
}
