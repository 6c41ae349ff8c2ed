// Dynamic triangle meshes (cloth): per-vertex positions and normals, lit on both sides with a
// front colour and a back colour.

// #include frame.wgsl (struct Frame, `frame` at group 0 binding 0, srgb_to_linear, to_target, shade)

// sRGB rgba of the front faces (counter-clockwise on screen) and of the back faces.
struct MeshColors {
  front: vec4f,
  back: vec4f,
}

@group(1) @binding(0) var<uniform> colors: MeshColors;

struct MeshOut {
  @builtin(position) clip: vec4f,
  @location(0) world: vec3f,
  @location(1) normal: vec3f,
}

@vertex
fn vs_mesh(@location(0) pos: vec3f, @location(1) normal: vec3f) -> MeshOut {
  var out: MeshOut;
  out.clip = frame.view_proj * vec4f(pos, 1.0);
  out.world = pos;
  out.normal = normal;
  return out;
}

@fragment
fn fs_mesh(in: MeshOut, @builtin(front_facing) front: bool) -> @location(0) vec4f {
  var n = in.normal;
  let len = length(n);
  n = select(vec3f(0.0, 1.0, 0.0), n / len, len > 1e-12);
  var color = colors.front;
  if (!front) {
    n = -n;
    color = colors.back;
  }
  return vec4f(to_target(shade(srgb_to_linear(color.rgb), n, in.world, 32.0, 0.12)), 1.0);
}
