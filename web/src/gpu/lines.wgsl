// Unlit line segments (line-list topology, one pixel wide), one sRGB rgba colour per vertex.

// #include frame.wgsl (struct Frame, `frame` at group 0 binding 0, srgb_to_linear, to_target, shade)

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
