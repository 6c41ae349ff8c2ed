//! Extended position-based dynamics, Macklin, Müller, Chentanez 2016 ("XPBD: Position-Based
//! Simulation of Compliant Constrained Dynamics"): each constraint keeps a Lagrange multiplier
//! λ (reset every substep) and has a compliance α (inverse stiffness, m/N), so that the
//! result approaches the implicit solution of the elastic problem whatever the iteration count.

use super::mesh::Links;
use super::pbd::moved;
use super::sweep::{xpbd_pair, Points};

/// One Gauss–Seidel sweep of XPBD distance constraints C = |p1 − p2| − l0 (Eq. 18,
/// [`xpbd_pair`]) in link order, one link at a time:
///
/// α̃ = α/Δt²,  Δλ = (−C − α̃ λ) / (w1 + w2 + α̃),  p1 += w1 Δλ ∇C1,  p2 −= w2 Δλ ∇C1,
/// λ += Δλ,  with ∇C1 = (p1 − p2)/|p1 − p2|.
///
/// `alpha_tilde[kind]` is α̃ (1/kg) per link kind, `None` to skip that kind (bending off).
/// When `dp` is given it receives |Δp1| + |Δp2| of each link (the debug view). On a grid's
/// links this gives the same bits as the fast sweep [`super::sweep::sweep`].
pub fn project_links<P: Points + ?Sized>(
    links: &Links,
    alpha_tilde: [Option<f32>; 3],
    p: &mut P,
    w: &[f32],
    lambda: &mut [f32],
    mut dp: Option<&mut [f32]>,
) {
    for c in 0..links.len() {
        let Some(at) = alpha_tilde[links.kind[c] as usize] else {
            continue;
        };
        let (i, j) = (links.i[c] as usize, links.j[c] as usize);
        let before = (p.get(i), p.get(j));
        let (a, b, l) = xpbd_pair(before.0, before.1, w[i], w[j], lambda[c], links.rest[c], at);
        p.set(i, a);
        p.set(j, b);
        lambda[c] = l;
        if let Some(out) = dp.as_deref_mut() {
            out[c] = moved(p, i, j, before);
        }
    }
}
