//! JS wrappers of [`crate::ragdoll`]: a ragdoll built from a BVH text, its mocap playback
//! (body poses of the clip), go limp / drop, balls, stairs and obstacles, picking, joint drift,
//! the state hash, and the benchmark scene of `pantin ragdoll bench`.

use glam::{DQuat, DVec3};
use wasm_bindgen::prelude::*;

use super::*;

#[wasm_bindgen(typescript_custom_section)]
const RAGDOLL_RECORDS_TS: &str = r#"
/** What `RagdollJs.drift()` returns: joint anchor separation (m). */
export interface JointDrift {
  max: number;
  mean: number;
}
/** What `RagdollJs.pick()` returns when the ray hits something. */
export interface RayHit {
  /** 1: a ragdoll body, 2: scenery */
  kind: number;
  /** the body's index, -1 for scenery */
  body: number;
  /** along the ray (m) */
  distance: number;
}
"#;
use crate::common::bvh;
use crate::common::physics::clip_pose::{
    grid_world, placement, poses_at, run_world, state_at, RunSpec,
};
use crate::common::skeleton::Clip;
use crate::ragdoll::{
    build, BuildOptions, Formulation, Hit, JointKind, Limits, RagdollDesc, RagdollWorld,
    WorldParams,
};

fn clip_of(text: &str) -> Result<Clip, JsError> {
    let b = bvh::parse(text).map_err(|e| js_err(e.to_string()))?;
    Ok(Clip::from_bvh(&b))
}

fn formulation(code: u32) -> Formulation {
    if code == 1 {
        Formulation::Multibody
    } else {
        Formulation::Impulse
    }
}

/// Capsule endpoints (a then b, xyz each) of body poses.
fn capsule_ends(desc: &RagdollDesc, poses: &[(DVec3, DQuat)]) -> Vec<f32> {
    let mut out = Vec::with_capacity(6 * poses.len());
    for (b, (p, q)) in desc.bodies.iter().zip(poses) {
        let h = *q * DVec3::new(0.0, b.half_height, 0.0);
        for v in [*p - h, *p + h] {
            out.extend_from_slice(&[v.x as f32, v.y as f32, v.z as f32]);
        }
    }
    out
}

/// A ragdoll chapter scene: the clip, its ragdoll, and (after go limp or drop) the world.
#[wasm_bindgen]
pub struct RagdollJs {
    clip: Clip,
    desc: RagdollDesc,
    params: WorldParams,
    world: Option<RagdollWorld>,
    /// Shift of the mocap (lowest point of frame 0 on the ground, root over the origin).
    offset: DVec3,
    stairs: bool,
    obstacles: bool,
    /// Boxes of the scenery: centre xyz, half extents xyz.
    boxes: Vec<[f64; 6]>,
    ball_radius: Vec<f64>,
}

#[wasm_bindgen]
impl RagdollJs {
    /// Parses `text` and builds its ragdoll (radius scale `radius_scale`). Throws on a bad
    /// file or a skeleton that gets no ragdoll.
    #[wasm_bindgen(constructor)]
    pub fn new(name: &str, text: &str, radius_scale: f64) -> Result<RagdollJs, JsError> {
        let clip = clip_of(text)?;
        let desc = build(
            name,
            &clip,
            &BuildOptions {
                radius_scale,
                ..BuildOptions::default()
            },
        )
        .map_err(js_err)?;
        let base = poses_at(&desc, &clip, 0.0, DVec3::ZERO);
        let offset = placement(&desc, &base, 0.0, 0.0, 0.0);
        Ok(RagdollJs {
            clip,
            desc,
            params: WorldParams::default(),
            world: None,
            offset,
            stairs: false,
            obstacles: false,
            boxes: Vec::new(),
            ball_radius: Vec::new(),
        })
    }

    /// Sets a world parameter: gravity, friction, restitution, iterations, dt, damping,
    /// formulation (0 impulse, 1 multibody; applies at the next go limp / drop). Throws when
    /// out of range (the page clamps first).
    pub fn set_param(&mut self, key: &str, value: f64) -> Result<(), JsError> {
        let mut p = self.params;
        match key {
            "gravity" => p.gravity = value,
            "friction" => p.friction = value,
            "restitution" => p.restitution = value,
            "iterations" => p.iterations = value as usize,
            "dt" => p.dt = value,
            "damping" => p.damping = value,
            "formulation" => p.formulation = formulation(value as u32),
            other => return Err(js_err(format!("unknown ragdoll parameter '{other}'"))),
        }
        p.check().map_err(js_err)?;
        self.params = p;
        if let Some(w) = self.world.as_mut() {
            let mut live = p;
            live.formulation = w.params().formulation;
            w.set_params(live).map_err(js_err)?;
        }
        Ok(())
    }

    pub fn body_count(&self) -> usize {
        self.desc.len()
    }

    pub fn joint_count(&self) -> usize {
        self.desc.joints.len()
    }

    pub fn names(&self) -> Vec<String> {
        self.desc.bodies.iter().map(|b| b.name.clone()).collect()
    }

    /// Child body of each joint.
    pub fn joint_children(&self) -> Vec<u32> {
        self.desc.joints.iter().map(|j| j.child as u32).collect()
    }

    pub fn segments(&self) -> Vec<String> {
        self.desc
            .bodies
            .iter()
            .map(|b| b.segment.name().to_string())
            .collect()
    }

    pub fn radii(&self) -> Vec<f32> {
        self.desc.bodies.iter().map(|b| b.radius as f32).collect()
    }

    pub fn masses(&self) -> Vec<f64> {
        self.desc.bodies.iter().map(|b| b.mass).collect()
    }

    pub fn mass_sources(&self) -> Vec<String> {
        self.desc
            .bodies
            .iter()
            .map(|b| b.mass_source.to_string())
            .collect()
    }

    pub fn mass_table(&self) -> String {
        self.desc.mass_table.clone()
    }

    pub fn total_mass(&self) -> f64 {
        self.desc.total_mass
    }

    pub fn warnings(&self) -> Vec<String> {
        self.desc.warnings.clone()
    }

    /// Clip duration (s).
    pub fn duration(&self) -> f64 {
        self.clip.duration()
    }

    /// Capsule endpoints of the mocap at time `t` (s, looped), 6 floats per body.
    pub fn mocap_capsules(&self, t: f64) -> Vec<f32> {
        capsule_ends(
            &self.desc,
            &poses_at(&self.desc, &self.clip, t, self.offset),
        )
    }

    /// True once the ragdoll simulates (after go limp or drop).
    pub fn limp(&self) -> bool {
        self.world.is_some()
    }

    /// Back to the mocap (the world is dropped).
    pub fn play(&mut self) {
        self.world = None;
        self.ball_radius.clear();
    }

    fn new_world(&mut self) -> Result<RagdollWorld, JsError> {
        let mut w = RagdollWorld::new(self.params).map_err(js_err)?;
        for b in &self.boxes {
            w.add_box(DVec3::new(b[0], b[1], b[2]), DVec3::new(b[3], b[4], b[5]));
        }
        self.ball_radius.clear();
        Ok(w)
    }

    /// Goes limp at mocap time `t`: every body takes the clip's pose and finite-difference
    /// velocities (central, ±dt).
    pub fn go_limp(&mut self, t: f64) -> Result<(), JsError> {
        let st = state_at(&self.desc, &self.clip, t, self.params.dt, self.offset);
        let mut w = self.new_world()?;
        w.add_ragdoll(&self.desc, &st.poses, Some(&st.vels))
            .map_err(js_err)?;
        self.world = Some(w);
        Ok(())
    }

    /// Drops the ragdoll at rest in the mocap pose of time `t`, lowest point `height` m up.
    pub fn drop_from(&mut self, t: f64, height: f64) -> Result<(), JsError> {
        let base = poses_at(&self.desc, &self.clip, t, DVec3::ZERO);
        let root = base[self
            .desc
            .bodies
            .iter()
            .position(|b| b.parent.is_none())
            .unwrap_or(0)]
        .0;
        let off = placement(
            &self.desc,
            &base,
            root.x + self.offset.x,
            root.z + self.offset.z,
            height,
        );
        let poses: Vec<_> = base.iter().map(|(p, q)| (*p + off, *q)).collect();
        let mut w = self.new_world()?;
        w.add_ragdoll(&self.desc, &poses, None).map_err(js_err)?;
        self.world = Some(w);
        Ok(())
    }

    /// The scene of `pantin ragdoll run --limp-at T` (for the WASM = native test): same as
    /// go_limp with the current parameters, no scenery.
    pub fn run_scene(&mut self, limp_at: f64) -> Result<(), JsError> {
        let spec = RunSpec {
            count: 1,
            steps: 0,
            limp_at: Some(limp_at),
            drop: None,
        };
        self.world = Some(run_world(&self.desc, &self.clip, &spec, self.params).map_err(js_err)?);
        self.ball_radius.clear();
        Ok(())
    }

    /// Steps the world `n` times; returns the explosion message ("" when none).
    pub fn step(&mut self, n: u32) -> String {
        let Some(w) = self.world.as_mut() else {
            return String::new();
        };
        for _ in 0..n {
            w.step();
            if let Some(why) = w.explosion() {
                return why;
            }
        }
        String::new()
    }

    /// Simulated time since go limp / drop (s).
    pub fn time(&self) -> f64 {
        self.world.as_ref().map_or(0.0, |w| w.time())
    }

    /// Capsule endpoints of the simulated bodies (empty before go limp).
    pub fn capsules(&self) -> Vec<f32> {
        let Some(w) = &self.world else {
            return Vec::new();
        };
        let st: Vec<_> = w
            .bodies(0)
            .iter()
            .map(|b| (b.position, b.rotation))
            .collect();
        capsule_ends(&self.desc, &st)
    }

    /// Body states, 13 per body: position xyz, rotation xyzw, linear then angular velocity.
    pub fn bodies(&self) -> Vec<f64> {
        let Some(w) = &self.world else {
            return Vec::new();
        };
        let mut out = Vec::with_capacity(13 * self.desc.len());
        for b in w.bodies(0) {
            out.extend_from_slice(&b.position.to_array());
            out.extend_from_slice(&b.rotation.to_array());
            out.extend_from_slice(&b.linvel.to_array());
            out.extend_from_slice(&b.angvel.to_array());
        }
        out
    }

    /// The mocap's body states at `t` in the same layout (velocities by central differences).
    pub fn mocap_bodies(&self, t: f64) -> Vec<f64> {
        let st = state_at(&self.desc, &self.clip, t, self.params.dt, self.offset);
        let mut out = Vec::with_capacity(13 * self.desc.len());
        for ((p, q), (v, w)) in st.poses.iter().zip(&st.vels) {
            out.extend_from_slice(&p.to_array());
            out.extend_from_slice(&q.to_array());
            out.extend_from_slice(&v.to_array());
            out.extend_from_slice(&w.to_array());
        }
        out
    }

    /// Joint drift, the separation of each joint's two anchors (m): a `JointDrift` object.
    #[wasm_bindgen(unchecked_return_type = "JointDrift")]
    pub fn drift(&self) -> JsValue {
        let (max, mean) = self.world.as_ref().map_or((0.0, 0.0), |w| w.joint_drift());
        record(&[("max", max.into()), ("mean", mean.into())])
    }

    /// Largest body speed (m/s).
    pub fn max_speed(&self) -> f64 {
        self.world.as_ref().map_or(0.0, |w| w.max_speed().0)
    }

    /// FNV-1a hash of the state (as `pantin ragdoll run` prints it).
    pub fn hash(&self) -> String {
        self.world.as_ref().map_or_else(String::new, |w| w.hash())
    }

    /// Throws a ball (radius m, mass kg) from `origin` along `dir` at `speed` m/s.
    #[allow(clippy::too_many_arguments)]
    pub fn throw_ball(
        &mut self,
        ox: f64,
        oy: f64,
        oz: f64,
        dx: f64,
        dy: f64,
        dz: f64,
        speed: f64,
        radius: f64,
        mass: f64,
    ) -> Result<(), JsError> {
        let w = self
            .world
            .as_mut()
            .ok_or_else(|| js_err("go limp or drop the ragdoll first".into()))?;
        let d = DVec3::new(dx, dy, dz).normalize_or_zero();
        if d == DVec3::ZERO || !(speed.is_finite() && radius > 0.0 && radius < 1.0 && mass > 0.0) {
            return Err(js_err("bad ball: direction, speed, radius or mass".into()));
        }
        w.add_ball(DVec3::new(ox, oy, oz) + d * 0.3, d * speed, radius, mass);
        self.ball_radius.push(radius);
        Ok(())
    }

    /// Balls: xyz then radius, 4 floats each.
    pub fn balls(&self) -> Vec<f32> {
        let Some(w) = &self.world else {
            return Vec::new();
        };
        w.balls()
            .iter()
            .zip(&self.ball_radius)
            .flat_map(|(p, r)| [p.x as f32, p.y as f32, p.z as f32, *r as f32])
            .collect()
    }

    /// What the ray hits first: a `RayHit` object, or `undefined` when it hits nothing.
    #[wasm_bindgen(unchecked_return_type = "RayHit | undefined")]
    pub fn pick(&self, ox: f64, oy: f64, oz: f64, dx: f64, dy: f64, dz: f64) -> JsValue {
        let Some(w) = &self.world else {
            return JsValue::UNDEFINED;
        };
        let hit = |kind: f64, body: f64, d: f64| {
            record(&[
                ("kind", kind.into()),
                ("body", body.into()),
                ("distance", d.into()),
            ])
        };
        match w.cast_ray(DVec3::new(ox, oy, oz), DVec3::new(dx, dy, dz), 100.0) {
            Some((Hit::Body { body, .. }, d)) => hit(1.0, body as f64, d),
            Some((Hit::Scenery, d)) => hit(2.0, -1.0, d),
            None => JsValue::UNDEFINED,
        }
    }

    /// Stairs (five steps of 15 cm, 1.5 m in front of the ragdoll along +x) and obstacles (two
    /// boxes); applies at the next go limp / drop.
    pub fn set_scenery(&mut self, stairs: bool, obstacles: bool) {
        self.stairs = stairs;
        self.obstacles = obstacles;
        self.boxes.clear();
        if stairs {
            for k in 0..5 {
                let h = 0.15 * (k + 1) as f64;
                self.boxes
                    .push([0.8 + 0.3 * k as f64, h / 2.0, 0.0, 0.15, h / 2.0, 1.0]);
            }
        }
        if obstacles {
            self.boxes.push([-0.9, 0.2, 0.6, 0.25, 0.2, 0.25]);
            self.boxes.push([0.0, 0.12, -0.9, 0.6, 0.12, 0.15]);
        }
    }

    /// Scenery boxes: centre xyz, half extents xyz (6 floats each).
    pub fn boxes(&self) -> Vec<f32> {
        self.boxes
            .iter()
            .flat_map(|b| b.map(|x| x as f32))
            .collect()
    }

    /// Joint frames and limits for drawing: per joint, the anchor (world), the parent-side
    /// joint frame (rotation xyzw, world), the child's joint-frame y axis (world), kind (0 ball,
    /// 1 hinge), and the limits (ball: swing x, swing z, twist lo, twist hi; hinge: lo, hi, 0, 0):
    /// 15 floats per joint. Uses the simulated bodies after go limp, else the mocap at `t`.
    pub fn joint_frames(&self, t: f64) -> Vec<f64> {
        let poses: Vec<(DVec3, DQuat)> = match &self.world {
            Some(w) => w
                .bodies(0)
                .iter()
                .map(|b| (b.position, b.rotation))
                .collect(),
            None => poses_at(&self.desc, &self.clip, t, self.offset),
        };
        let mut out = Vec::with_capacity(15 * self.desc.joints.len());
        for j in &self.desc.joints {
            let (pp, pr) = poses[j.parent];
            let (_, cr) = poses[j.child];
            let anchor = pp + pr * j.anchor_parent;
            let f = pr * j.frame_parent;
            let y = cr * j.frame_child * DVec3::Y;
            out.extend_from_slice(&anchor.to_array());
            out.extend_from_slice(&f.to_array());
            out.extend_from_slice(&y.to_array());
            match j.limits {
                Limits::Ball { swing, twist } => {
                    out.extend_from_slice(&[0.0, swing[0], swing[1], twist[0], twist[1]]);
                }
                Limits::Hinge([lo, hi]) => out.extend_from_slice(&[1.0, lo, hi, 0.0, 0.0]),
            }
            debug_assert!(matches!(j.kind, JointKind::Ball | JointKind::Hinge));
        }
        out
    }
}

/// The benchmark scene of `pantin ragdoll bench` (grid of passive ragdolls dropped 1 m),
/// timed by the page.
#[wasm_bindgen]
pub struct RagdollBenchJs {
    world: RagdollWorld,
}

#[wasm_bindgen]
impl RagdollBenchJs {
    #[wasm_bindgen(constructor)]
    pub fn new(
        text: &str,
        count: usize,
        formulation_code: u32,
        iterations: usize,
        dt: f64,
    ) -> Result<RagdollBenchJs, JsError> {
        if !(1..=10_000).contains(&count) {
            return Err(js_err(format!("count must be in [1, 10000], got {count}")));
        }
        let clip = clip_of(text)?;
        let desc = build("bench", &clip, &BuildOptions::default()).map_err(js_err)?;
        let params = WorldParams {
            iterations,
            dt,
            formulation: formulation(formulation_code),
            ..WorldParams::default()
        };
        Ok(RagdollBenchJs {
            world: grid_world(&desc, &clip, count, params).map_err(js_err)?,
        })
    }

    pub fn step(&mut self, n: u32) {
        for _ in 0..n {
            self.world.step();
        }
    }

    pub fn bodies(&self) -> usize {
        self.world.body_count()
    }

    pub fn hash(&self) -> String {
        self.world.hash()
    }
}
