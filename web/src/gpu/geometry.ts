// Static meshes for instancing (capsule/sphere, cube) and CPU helpers for dynamic meshes.

/**
 * Unit capsule along +y: a UV sphere cut at the equator. Vertex = (x, y, z, w) where (x, y, z)
 * is the point on the unit sphere (and its normal) and w says which end it belongs to
 * (0: endpoint a, 1: endpoint b). The two equator rings are joined by the cylinder band; with
 * a = b the band collapses and the capsule is a sphere. Triangles are counter-clockwise seen
 * from outside.
 */
export function capsuleMesh(slices: number, ringsPerHalf: number): { vertices: Float32Array; indices: Uint16Array } {
  const ringCount = 2 * (ringsPerHalf + 1);
  const vertices = new Float32Array(ringCount * slices * 4);
  let v = 0;
  for (let r = 0; r < ringCount; r++) {
    const top = r <= ringsPerHalf;
    const k = top ? r : r - (ringsPerHalf + 1);
    const phi = (Math.PI / 2) * (top ? k / ringsPerHalf : 1 + k / ringsPerHalf); // angle from +y
    for (let s = 0; s < slices; s++) {
      const theta = (2 * Math.PI * s) / slices;
      vertices[v++] = Math.sin(phi) * Math.cos(theta);
      vertices[v++] = Math.cos(phi);
      vertices[v++] = Math.sin(phi) * Math.sin(theta);
      vertices[v++] = top ? 1 : 0;
    }
  }
  const indices = new Uint16Array((ringCount - 1) * slices * 6);
  let i = 0;
  for (let r = 0; r + 1 < ringCount; r++) {
    for (let s = 0; s < slices; s++) {
      const a = r * slices + s;
      const b = (r + 1) * slices + s;
      const c = (r + 1) * slices + ((s + 1) % slices);
      const d = r * slices + ((s + 1) % slices);
      indices.set([a, c, b, a, d, c], i);
      i += 6;
    }
  }
  return { vertices, indices };
}

/** Unit cube [-1, 1]³: 24 vertices (position xyz, normal xyz), 36 indices, counter-clockwise outside. */
export function cubeMesh(): { vertices: Float32Array; indices: Uint16Array } {
  // Each face: normal n and tangents u, v with u × v = n.
  const faces: [number[], number[], number[]][] = [
    [
      [1, 0, 0],
      [0, 1, 0],
      [0, 0, 1],
    ],
    [
      [-1, 0, 0],
      [0, 0, 1],
      [0, 1, 0],
    ],
    [
      [0, 1, 0],
      [0, 0, 1],
      [1, 0, 0],
    ],
    [
      [0, -1, 0],
      [1, 0, 0],
      [0, 0, 1],
    ],
    [
      [0, 0, 1],
      [1, 0, 0],
      [0, 1, 0],
    ],
    [
      [0, 0, -1],
      [0, 1, 0],
      [1, 0, 0],
    ],
  ];
  const vertices = new Float32Array(24 * 6);
  const indices = new Uint16Array(36);
  const corners = [
    [-1, -1],
    [1, -1],
    [1, 1],
    [-1, 1],
  ];
  faces.forEach(([n, u, w], f) => {
    corners.forEach(([cu, cv], k) => {
      const o = (4 * f + k) * 6;
      for (let j = 0; j < 3; j++) {
        vertices[o + j] = n[j]! + cu! * u[j]! + cv! * w[j]!;
        vertices[o + 3 + j] = n[j]!;
      }
    });
    indices.set(
      [0, 1, 2, 0, 2, 3].map((x) => 4 * f + x),
      6 * f,
    );
  });
  return { vertices, indices };
}

/**
 * Area-weighted vertex normals: n_i = normalise(Σ over triangles t ∋ i of (x1 − x0) × (x2 − x0)).
 * Vertices in no triangle (or only degenerate ones) get +y.
 */
export function computeNormals(x: Float32Array, indices: Uint32Array, out: Float32Array): Float32Array {
  out.fill(0);
  for (let t = 0; t + 2 < indices.length; t += 3) {
    const i0 = 3 * indices[t]!;
    const i1 = 3 * indices[t + 1]!;
    const i2 = 3 * indices[t + 2]!;
    const ax = x[i1]! - x[i0]!;
    const ay = x[i1 + 1]! - x[i0 + 1]!;
    const az = x[i1 + 2]! - x[i0 + 2]!;
    const bx = x[i2]! - x[i0]!;
    const by = x[i2 + 1]! - x[i0 + 1]!;
    const bz = x[i2 + 2]! - x[i0 + 2]!;
    const nx = ay * bz - az * by; // |a × b| = twice the triangle area
    const ny = az * bx - ax * bz;
    const nz = ax * by - ay * bx;
    for (const i of [i0, i1, i2]) {
      out[i] = out[i]! + nx;
      out[i + 1] = out[i + 1]! + ny;
      out[i + 2] = out[i + 2]! + nz;
    }
  }
  for (let i = 0; i < out.length; i += 3) {
    const l = Math.hypot(out[i]!, out[i + 1]!, out[i + 2]!);
    if (l > 0) {
      out[i] = out[i]! / l;
      out[i + 1] = out[i + 1]! / l;
      out[i + 2] = out[i + 2]! / l;
    } else {
      out[i] = 0;
      out[i + 1] = 1;
      out[i + 2] = 0;
    }
  }
  return out;
}

/** The unique edges of a triangle list, as a line-list index array (2 indices per edge). */
export function uniqueEdges(indices: Uint32Array, vertexCount: number): Uint32Array {
  const seen = new Set<number>();
  const edges: number[] = [];
  for (let t = 0; t + 2 < indices.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const p = indices[t + k]!;
      const q = indices[t + ((k + 1) % 3)]!;
      const lo = Math.min(p, q);
      const hi = Math.max(p, q);
      const key = lo * vertexCount + hi;
      if (!seen.has(key)) {
        seen.add(key);
        edges.push(lo, hi);
      }
    }
  }
  return Uint32Array.from(edges);
}
