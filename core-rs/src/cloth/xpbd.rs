//! Extended position-based dynamics, Macklin, Müller, Chentanez 2016 ("XPBD: Position-Based
//! Simulation of Compliant Constrained Dynamics"): each constraint keeps a Lagrange multiplier
//! λ (reset every substep) and has a compliance α (inverse stiffness, m/N), so that the
//! result approaches the implicit solution of the elastic problem whatever the iteration count.

use super::mesh::Links;
use super::pbd::moved;

/// One Gauss–Seidel sweep of XPBD distance constraints C = |p1 − p2| − l0 (Eq. 18):
///
/// α̃ = α/Δt²,  Δλ = (−C − α̃ λ) / (w1 + w2 + α̃),  p1 += w1 Δλ ∇C1,  p2 −= w2 Δλ ∇C1,
/// λ += Δλ,  with ∇C1 = (p1 − p2)/|p1 − p2|.
///
/// `alpha_tilde[kind]` is α̃ (1/kg) per link kind, `None` to skip that kind (bending off).
/// When `dp` is given it receives |Δp1| + |Δp2| of each link (the debug view).
pub fn project_links(
    links: &Links,
    alpha_tilde: [Option<f32>; 3],
    p: &mut [f32],
    w: &[f32],
    lambda: &mut [f32],
    mut dp: Option<&mut [f32]>,
) {
    for c in 0..links.len() {
        let Some(at) = alpha_tilde[links.kind[c] as usize] else {
            continue;
        };
        let (i, j) = (links.i[c] as usize, links.j[c] as usize);
        let (w1, w2) = (w[i], w[j]);
        let ws = w1 + w2 + at;
        if ws == 0.0 {
            continue;
        }
        let (a, b) = (3 * i, 3 * j);
        let before = dp
            .as_ref()
            .map(|_| [p[a], p[a + 1], p[a + 2], p[b], p[b + 1], p[b + 2]]);
        // p1 − p2
        let dx = p[a] - p[b];
        let dy = p[a + 1] - p[b + 1];
        let dz = p[a + 2] - p[b + 2];
        let l = f32::sqrt(dx * dx + dy * dy + dz * dz);
        if l <= 0.0 {
            continue;
        }
        // C = |p1 − p2| − l0
        let cv = l - links.rest[c];
        // Δλ = (−C − α̃ λ) / (w1 + w2 + α̃)
        let dl = (-cv - at * lambda[c]) / ws;
        lambda[c] += dl;
        // Δp1 = w1 Δλ (p1 − p2)/|p1 − p2|
        let s = dl / l;
        p[a] += w1 * s * dx;
        p[a + 1] += w1 * s * dy;
        p[a + 2] += w1 * s * dz;
        p[b] -= w2 * s * dx;
        p[b + 1] -= w2 * s * dy;
        p[b + 2] -= w2 * s * dz;
        if let (Some(out), Some(bf)) = (dp.as_deref_mut(), before) {
            out[c] = moved(p, i, j, &bf);
        }
    }
}
