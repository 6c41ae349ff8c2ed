//! What the runs report: joint drift (how far the joints came apart), top speed, the
//! explosion check that stops a run, and the state hash that proves two runs (or WASM and
//! native) took the same steps bit for bit.

use crate::common::hash::Fnv64;

use super::RagdollWorld;

impl RagdollWorld {
    /// Joint drift of every ragdoll: separation of the two anchors of each joint (m), max and
    /// mean over all joints of all ragdolls.
    pub fn joint_drift(&self) -> (f64, f64) {
        let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0usize);
        for (r, inst) in self.ragdolls.iter().enumerate() {
            let st = self.bodies(r);
            for j in &inst.desc.joints {
                let a = st[j.parent].position + st[j.parent].rotation * j.anchor_parent;
                let b = st[j.child].position + st[j.child].rotation * j.anchor_child;
                let d = (a - b).length();
                max = max.max(d);
                sum += d;
                n += 1;
            }
        }
        (max, if n > 0 { sum / n as f64 } else { 0.0 })
    }

    /// Largest body speed (m/s) and true when a body's state is not finite.
    pub fn max_speed(&self) -> (f64, bool) {
        let mut m = 0.0f64;
        let mut bad = false;
        for inst in &self.ragdolls {
            for &h in &inst.bodies {
                let b = &self.world.bodies[h];
                let v = b.linvel();
                let p = b.translation();
                if !(v.is_finite()
                    && p.is_finite()
                    && b.angvel().is_finite()
                    && b.rotation().is_finite())
                {
                    bad = true;
                } else {
                    m = m.max(v.length() as f64);
                }
            }
        }
        (m, bad)
    }

    /// Why the simulation should stop, if it should: a non-finite state, a body faster than
    /// 100 m/s, or one farther than 1 km.
    pub fn explosion(&self) -> Option<String> {
        let (v, bad) = self.max_speed();
        if bad {
            return Some(format!(
                "a body's state is not finite (NaN or infinity) after step {}",
                self.steps
            ));
        }
        if v > 100.0 {
            return Some(format!(
                "a body moves at {v:.0} m/s after step {} (runaway: limit 100 m/s)",
                self.steps
            ));
        }
        for inst in &self.ragdolls {
            for &h in &inst.bodies {
                let p = self.world.bodies[h].translation();
                if p.length() > 1000.0 {
                    return Some(format!(
                        "a body is {:.0} m from the origin after step {}",
                        p.length(),
                        self.steps
                    ));
                }
            }
        }
        None
    }

    /// FNV-1a hash of every ragdoll body's and ball's pose and velocities (f32 bit patterns).
    pub fn hash(&self) -> String {
        let mut h = Fnv64::new();
        let mut put = |v: &[f32]| {
            for x in v {
                h.write(&x.to_bits().to_le_bytes());
            }
        };
        for inst in &self.ragdolls {
            for &b in &inst.bodies {
                let rb = &self.world.bodies[b];
                let p = rb.position();
                put(&p.translation.to_array());
                put(&p.rotation.to_array());
                put(&rb.linvel().to_array());
                put(&rb.angvel().to_array());
            }
        }
        for &b in &self.balls {
            let rb = &self.world.bodies[b];
            put(&rb.translation().to_array());
            put(&rb.linvel().to_array());
        }
        h.hex()
    }
}
