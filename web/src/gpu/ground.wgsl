// The ground: a lit square in the plane y = frame.ground.y, centred under the origin, with grid
// lines every frame.ground.z metres (darker every 10th), the x axis tinted red and the z axis blue.

// #include frame.wgsl (struct Frame, `frame` at group 0 binding 0, srgb_to_linear, to_target, shade)

struct GroundOut {
  @builtin(position) clip: vec4f,
  @location(0) world: vec3f,
}

@vertex
fn vs_ground(@builtin(vertex_index) vi: u32) -> GroundOut {
  // Two triangles, counter-clockwise seen from above.
  var corners = array<vec2f, 6>(
    vec2f(-1.0, -1.0), vec2f(-1.0, 1.0), vec2f(1.0, -1.0),
    vec2f(1.0, -1.0), vec2f(-1.0, 1.0), vec2f(1.0, 1.0),
  );
  let c = corners[vi] * (0.5 * frame.ground.x);
  let world = vec3f(c.x, frame.ground.y, c.y);
  var out: GroundOut;
  out.clip = frame.view_proj * vec4f(world, 1.0);
  out.world = world;
  return out;
}

// Coverage in [0, 1] of grid lines of period 1 in uv, about one pixel wide (screen derivatives).
fn grid_lines(uv: vec2f) -> f32 {
  let w = max(fwidth(uv), vec2f(1e-6));
  let d = abs(fract(uv - 0.5) - 0.5) / w;
  // Lines thinner than a pixel apart fade out instead of aliasing.
  let density = clamp(1.5 - 2.0 * max(w.x, w.y), 0.0, 1.0);
  return (1.0 - min(min(d.x, d.y), 1.0)) * density;
}

@fragment
fn fs_ground(in: GroundOut) -> @location(0) vec4f {
  let step = max(frame.ground.z, 1e-6);
  let uv = in.world.xz / step;
  let minor = grid_lines(uv);
  let major = grid_lines(uv / 10.0);
  // Axis lines: z = 0 is the x axis (red), x = 0 is the z axis (blue).
  let aw = max(fwidth(in.world.xz), vec2f(1e-6)) * 1.5;
  let on_x_axis = 1.0 - min(abs(in.world.z) / aw.y, 1.0);
  let on_z_axis = 1.0 - min(abs(in.world.x) / aw.x, 1.0);

  var albedo = srgb_to_linear(vec3f(0.74, 0.74, 0.70));
  albedo = mix(albedo, srgb_to_linear(vec3f(0.55, 0.55, 0.53)), minor * 0.6);
  albedo = mix(albedo, srgb_to_linear(vec3f(0.40, 0.40, 0.40)), major * 0.8);
  albedo = mix(albedo, srgb_to_linear(vec3f(0.75, 0.25, 0.22)), on_x_axis);
  albedo = mix(albedo, srgb_to_linear(vec3f(0.22, 0.35, 0.80)), on_z_axis);
  return vec4f(to_target(shade(albedo, vec3f(0.0, 1.0, 0.0), in.world, 16.0, 0.05)), 1.0);
}
