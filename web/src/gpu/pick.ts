// Ray helpers for picking: a ray is x(t) = origin + t·dir, t ≥ 0. `dir` need not be normalised;
// t is then in units of |dir|.

type V3 = ArrayLike<number>;

/** First t ≥ 0 where the ray meets the sphere |x − c| = r, or null. */
export function raySphere(origin: V3, dir: V3, center: V3, r: number): number | null {
  const ox = origin[0]! - center[0]!;
  const oy = origin[1]! - center[1]!;
  const oz = origin[2]! - center[2]!;
  const dx = dir[0]!;
  const dy = dir[1]!;
  const dz = dir[2]!;
  // |o + t d|² = r²  ⇔  a t² + 2 b t + c = 0
  const a = dx * dx + dy * dy + dz * dz;
  const b = ox * dx + oy * dy + oz * dz;
  const c = ox * ox + oy * oy + oz * oz - r * r;
  const disc = b * b - a * c;
  if (a === 0 || disc < 0) return null;
  const s = Math.sqrt(disc);
  const t0 = (-b - s) / a;
  if (t0 >= 0) return t0;
  const t1 = (-b + s) / a; // the origin is inside the sphere
  return t1 >= 0 ? t1 : null;
}

/** t ≥ 0 where the ray meets the plane through `point` with normal `normal`, or null. */
export function rayPlane(origin: V3, dir: V3, point: V3, normal: V3): number | null {
  // (o + t d − p) · n = 0  ⇔  t = (p − o) · n / (d · n)
  const dn = dir[0]! * normal[0]! + dir[1]! * normal[1]! + dir[2]! * normal[2]!;
  if (Math.abs(dn) < 1e-12) return null;
  const t =
    ((point[0]! - origin[0]!) * normal[0]! +
      (point[1]! - origin[1]!) * normal[1]! +
      (point[2]! - origin[2]!) * normal[2]!) /
    dn;
  return t >= 0 ? t : null;
}

/**
 * Index of the point (xyz triples) nearest to the ray, counting only points in front of the
 * origin whose distance to the ray is at most `maxDist` (same unit as the points); -1 if none.
 */
export function closestPointIndex(origin: V3, dir: V3, points: Float32Array, maxDist: number): number {
  const dx = dir[0]!;
  const dy = dir[1]!;
  const dz = dir[2]!;
  const dd = dx * dx + dy * dy + dz * dz;
  if (dd === 0) return -1;
  let best = -1;
  let bestD2 = maxDist * maxDist;
  const n = Math.floor(points.length / 3);
  for (let i = 0; i < n; i++) {
    const px = points[3 * i]! - origin[0]!;
    const py = points[3 * i + 1]! - origin[1]!;
    const pz = points[3 * i + 2]! - origin[2]!;
    const t = (px * dx + py * dy + pz * dz) / dd; // projection of the point on the ray
    if (t < 0) continue;
    const ex = px - t * dx;
    const ey = py - t * dy;
    const ez = pz - t * dz;
    const d2 = ex * ex + ey * ey + ez * ez;
    if (d2 <= bestD2) {
      bestD2 = d2;
      best = i;
    }
  }
  return best;
}
