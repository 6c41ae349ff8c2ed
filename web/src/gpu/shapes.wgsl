// Instanced lit shapes. Spheres and capsules share one unit-capsule mesh (a sphere is a capsule
// with a = b); boxes use a unit cube. Colours arrive in sRGB and are lit in linear light;
// `to_target` applies the sRGB curve when the canvas format does not.

// #include frame.wgsl (struct Frame, `frame` at group 0 binding 0, srgb_to_linear, to_target, shade)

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
