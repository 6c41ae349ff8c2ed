// Height fields read straight from the simulation's storage buffers: terrain height g and water
// depth eta, both f32 arrays of nx·ny values, index = j·nx + i, cell size dx. Vertex (i, j) lies
// at x = x0 + i·dx, z = z0 + j·dx. No vertex buffer: the vertex index names the grid corner.

// #include frame.wgsl (struct Frame, `frame` at group 0 binding 0, srgb_to_linear, to_target, shade)

// Layout mirrors `setColors` of HeightFieldImpl in heightfield.ts.
struct Field {
  nx: u32,
  ny: u32,
  dx: f32,                // cell size (m)
  eps: f32,               // water thinner than this (m) is not drawn
  origin: vec2f,          // (x0, z0) of vertex (0, 0) (m)
  height_range: vec2f,    // terrain heights mapped to terrain_low .. terrain_high (m)
  terrain_low: vec4f,     // sRGB
  terrain_high: vec4f,    // sRGB
  water_shallow: vec4f,   // sRGB, alpha = opacity
  water_deep: vec4f,      // sRGB, alpha = opacity
  misc: vec4f,            // x: depth (m) at which water takes the deep colour
  stride: u32,            // grid points per drawn cell (heightfield.ts MAX_DRAWN_CELLS)
  cells_x: u32,           // drawn cells along x: ⌈(nx − 1) / stride⌉
}

@group(1) @binding(0) var<uniform> field: Field;
@group(1) @binding(1) var<storage, read> g: array<f32>;
@group(1) @binding(2) var<storage, read> eta: array<f32>;

// Grid point (i, j) of vertex `vi`: 6 vertices per drawn cell, two triangles counter-clockwise
// from above. A drawn cell spans `stride` grid cells (the last one of a row or column fewer).
fn corner_of(vi: u32) -> vec2i {
  var corner = array<vec2u, 6>(
    vec2u(0u, 0u), vec2u(0u, 1u), vec2u(1u, 0u),
    vec2u(1u, 0u), vec2u(0u, 1u), vec2u(1u, 1u),
  );
  let cell = vi / 6u;
  let p = (vec2u(cell % field.cells_x, cell / field.cells_x) + corner[vi % 6u]) * field.stride;
  return vec2i(min(p, vec2u(field.nx - 1u, field.ny - 1u)));
}

// Array index of grid point (i, j), clamped to the grid.
fn index_of(i: i32, j: i32) -> u32 {
  let ic = u32(clamp(i, 0, i32(field.nx) - 1));
  let jc = u32(clamp(j, 0, i32(field.ny) - 1));
  return jc * field.nx + ic;
}

fn terrain_at(i: i32, j: i32) -> f32 {
  return g[index_of(i, j)];
}

// Free surface h = g + eta.
fn surface_at(i: i32, j: i32) -> f32 {
  let k = index_of(i, j);
  return g[k] + eta[k];
}

fn world_xz(c: vec2i) -> vec2f {
  return field.origin + vec2f(c) * field.dx;
}

struct FieldOut {
  @builtin(position) clip: vec4f,
  @location(0) world: vec3f,
  @location(1) normal: vec3f,
  @location(2) value: f32, // terrain: height g (m); water: depth eta (m)
}

@vertex
fn vs_terrain(@builtin(vertex_index) vi: u32) -> FieldOut {
  let c = corner_of(vi);
  let y = terrain_at(c.x, c.y);
  // Normal from central differences over ±stride grid points (the drawn mesh's spacing):
  // n ∝ (−∂g/∂x, 1, −∂g/∂z).
  let s = i32(field.stride);
  let span = 2.0 * f32(s) * field.dx;
  let dgdx = (terrain_at(c.x + s, c.y) - terrain_at(c.x - s, c.y)) / span;
  let dgdz = (terrain_at(c.x, c.y + s) - terrain_at(c.x, c.y - s)) / span;
  let xz = world_xz(c);
  let world = vec3f(xz.x, y, xz.y);
  var out: FieldOut;
  out.clip = frame.view_proj * vec4f(world, 1.0);
  out.world = world;
  out.normal = vec3f(-dgdx, 1.0, -dgdz);
  out.value = y;
  return out;
}

@fragment
fn fs_terrain(in: FieldOut) -> @location(0) vec4f {
  let span = max(field.height_range.y - field.height_range.x, 1e-6);
  let t = clamp((in.value - field.height_range.x) / span, 0.0, 1.0);
  let albedo = mix(srgb_to_linear(field.terrain_low.rgb), srgb_to_linear(field.terrain_high.rgb), t);
  var n = normalize(in.normal);
  if (n.y < 0.0) {
    n = -n;
  }
  return vec4f(to_target(shade(albedo, n, in.world, 16.0, 0.05)), 1.0);
}

@vertex
fn vs_water(@builtin(vertex_index) vi: u32) -> FieldOut {
  let c = corner_of(vi);
  let k = index_of(c.x, c.y);
  let depth = eta[k];
  var y = g[k] + depth;
  if (depth <= field.eps) {
    // Dry corner: sink it below the terrain so the shoreline cuts the triangle.
    y = g[k] - 0.1 * field.dx;
  }
  let s = i32(field.stride);
  let span = 2.0 * f32(s) * field.dx;
  let dhdx = (surface_at(c.x + s, c.y) - surface_at(c.x - s, c.y)) / span;
  let dhdz = (surface_at(c.x, c.y + s) - surface_at(c.x, c.y - s)) / span;
  let xz = world_xz(c);
  let world = vec3f(xz.x, y, xz.y);
  var out: FieldOut;
  out.clip = frame.view_proj * vec4f(world, 1.0);
  out.world = world;
  out.normal = vec3f(-dhdx, 1.0, -dhdz);
  out.value = depth;
  return out;
}

@fragment
fn fs_water(in: FieldOut) -> @location(0) vec4f {
  if (in.value <= field.eps) {
    discard;
  }
  let t = clamp(in.value / max(field.misc.x, 1e-6), 0.0, 1.0);
  let c = mix(field.water_shallow, field.water_deep, t);
  var n = normalize(in.normal);
  if (n.y < 0.0) {
    n = -n;
  }
  return vec4f(to_target(shade(srgb_to_linear(c.rgb), n, in.world, 96.0, 0.6)), c.a);
}
