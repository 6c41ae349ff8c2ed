//! The slide's indicators, as plain functions of points in the ground plane (x, z): the
//! support polygon (convex hull), its centre, the signed distance of a point to it, the
//! centre of pressure and the capture point.

/// A point of the ground plane: (x, z) in metres.
pub type P2 = [f64; 2];

fn cross(o: P2, a: P2, b: P2) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// The convex hull of `points` by Andrew's monotone chain: the corners in counter-clockwise
/// order of the (x, z) plane (seen with x right and z up), without collinear points; one or
/// two points for degenerate input; empty for none.
pub fn convex_hull(points: &[P2]) -> Vec<P2> {
    let mut p: Vec<P2> = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut h: Vec<P2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &P2>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    if h.len() < 3 {
        // every point on one line: its two ends
        h.truncate(2);
    }
    h
}

fn seg_dist(p: P2, a: P2, b: P2) -> f64 {
    let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dz * dz;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ez) = (p[0] - a[0] - t * dx, p[1] - a[1] - t * dz);
    (ex * ex + ez * ez).sqrt()
}

/// Signed distance of `p` to the boundary of the convex polygon `hull` (counter-clockwise,
/// as [`convex_hull`] gives it): positive inside, negative outside. A segment or a point
/// has no inside: minus the distance. `None` for no polygon.
pub fn signed_distance(hull: &[P2], p: P2) -> Option<f64> {
    match hull.len() {
        0 => None,
        1 => Some(-seg_dist(p, hull[0], hull[0])),
        2 => Some(-seg_dist(p, hull[0], hull[1])),
        n => {
            let mut inside = true;
            let mut d = f64::INFINITY;
            for i in 0..n {
                let (a, b) = (hull[i], hull[(i + 1) % n]);
                if cross(a, b, p) < 0.0 {
                    inside = false;
                }
                d = d.min(seg_dist(p, a, b));
            }
            Some(if inside { d } else { -d })
        }
    }
}

/// The polygon's centre: the area centroid (the mean of the corners for a segment or a
/// point); `None` for no polygon.
pub fn centre(hull: &[P2]) -> Option<P2> {
    let n = hull.len();
    if n == 0 {
        return None;
    }
    let mean = |h: &[P2]| {
        let s = h.iter().fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
        [s[0] / h.len() as f64, s[1] / h.len() as f64]
    };
    if n < 3 {
        return Some(mean(hull));
    }
    let (mut a, mut cx, mut cz) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (p, q) = (hull[i], hull[(i + 1) % n]);
        let c = p[0] * q[1] - q[0] * p[1];
        a += c;
        cx += (p[0] + q[0]) * c;
        cz += (p[1] + q[1]) * c;
    }
    if a.abs() < 1e-15 {
        return Some(mean(hull));
    }
    Some([cx / (3.0 * a), cz / (3.0 * a)])
}

/// The centre of pressure: the normal-force-weighted mean of the contact points
/// `(point, normal force)`; `None` when no force pushes.
pub fn centre_of_pressure(contacts: &[(P2, f64)]) -> Option<P2> {
    let (mut s, mut x, mut z) = (0.0, 0.0, 0.0);
    for &(p, f) in contacts {
        s += f;
        x += f * p[0];
        z += f * p[1];
    }
    (s > 0.0).then(|| [x / s, z / s])
}

/// The linear inverted pendulum's ω = √(g/h) (1/s).
pub fn lip_omega(g: f64, h: f64) -> f64 {
    (g / h.max(1e-6)).sqrt()
}

/// The capture point p_C = p_G + ṗ_G/ω (ground plane) of a COM at `com` (x, z) moving at
/// `vel` (x, z) at height `h` under gravity `g`.
pub fn capture_point(com: P2, vel: P2, g: f64, h: f64) -> P2 {
    let w = lip_omega(g, h);
    [com[0] + vel[0] / w, com[1] + vel[1] / w]
}

/// The point of the convex polygon `hull` (counter-clockwise) nearest to `p`: `p` itself
/// inside, else its projection on the nearest edge; `p` for no polygon.
pub fn closest_in(hull: &[P2], p: P2) -> P2 {
    let proj = |a: P2, b: P2| -> P2 {
        let d = [b[0] - a[0], b[1] - a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let t = if l2 > 0.0 {
            (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        [a[0] + t * d[0], a[1] + t * d[1]]
    };
    match hull.len() {
        0 => p,
        1 => hull[0],
        n => {
            if n >= 3 && (0..n).all(|i| cross(hull[i], hull[(i + 1) % n], p) >= 0.0) {
                return p;
            }
            let mut best = hull[0];
            let mut bd = f64::INFINITY;
            for i in 0..n {
                let q = proj(hull[i], hull[(i + 1) % n]);
                let d = (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2);
                if d < bd {
                    bd = d;
                    best = q;
                }
            }
            best
        }
    }
}
