//! PD control (chapter `pd_tracking`): the rotation error and the PD law against
//! hand-computed cases, the targets of a clip, the mass-scaled gains and the stability
//! limit of explicit PD.

use std::f64::consts::PI;

use glam::{DQuat, DVec3};
use pantin_core::common::bvh;
use pantin_core::common::skeleton::slerp;
use pantin_core::common::skeleton::Clip;
use pantin_core::pd_tracking::gains::{explicit_dt_limit, joint_gains, GroupScale, JointGroup};
use pantin_core::pd_tracking::pd::{clamp_norm, pd_force, pd_torque, rotation_error, Dof, PdGains};
use pantin_core::pd_tracking::reference::Reference;
use pantin_core::pd_tracking::rotation::{angle, exp, log};
use pantin_core::pd_tracking::TrackingStats;

fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).length() <= tol
}

const G: PdGains = PdGains {
    kp: 100.0,
    kd: 10.0,
    tau_max: f64::INFINITY,
};

#[test]
fn zero_error_gives_zero_torque() {
    let q = DQuat::from_euler(glam::EulerRot::ZYX, 0.3, -1.1, 2.0);
    let w = DVec3::new(0.5, -2.0, 1.0);
    let tau = pd_torque(Dof::Ball, &G, q, q, w, w);
    assert_eq!(tau, DVec3::ZERO);
    // −q is the same rotation
    let tau = pd_torque(Dof::Ball, &G, q, -q, w, w);
    assert!(tau.length() < 1e-12, "{tau}");
}

#[test]
fn small_angles_give_the_euler_angle_difference() {
    // q_d = Rz(a)·Ry(b)·Rx(c) with tiny angles, q = identity: the rotation vector is
    // (c, b, a) to second order
    for &(a, b, c) in &[(1e-4, -2e-4, 3e-4), (-5e-5, 1e-5, 2e-5)] {
        let q_d = DQuat::from_rotation_z(a) * DQuat::from_rotation_y(b) * DQuat::from_rotation_x(c);
        let e = rotation_error(q_d, DQuat::IDENTITY);
        let expect = DVec3::new(c, b, a);
        assert!(close(e, expect, 1e-7), "{e} vs {expect}");
        // the torque is kp times it
        let tau = pd_torque(
            Dof::Ball,
            &G,
            q_d,
            DQuat::IDENTITY,
            DVec3::ZERO,
            DVec3::ZERO,
        );
        assert!(close(tau, expect * 100.0, 1e-5));
    }
    // a pure rotation about the parent's z on top of any q: exactly that angle
    let q = DQuat::from_euler(glam::EulerRot::XYZ, 0.7, 0.2, -0.4);
    let e = rotation_error(DQuat::from_rotation_z(0.25) * q, q);
    assert!(close(e, DVec3::new(0.0, 0.0, 0.25), 1e-12), "{e}");
    // the error is in the parent frame: a child-frame turn q·Rz(δ) shows up as q·(0,0,δ)
    let e = rotation_error(q * DQuat::from_rotation_z(0.25), q);
    assert!(close(e, q * DVec3::new(0.0, 0.0, 0.25), 1e-12), "{e}");
}

#[test]
fn errors_take_the_shortest_arc_across_180_degrees() {
    // 190° about z is −170° about z
    let e = rotation_error(DQuat::from_rotation_z(190f64.to_radians()), DQuat::IDENTITY);
    assert!(
        close(e, DVec3::new(0.0, 0.0, -170f64.to_radians()), 1e-12),
        "{e}"
    );
    // 170° ahead of −20° is 190°, i.e. −170°
    let e = rotation_error(
        DQuat::from_rotation_z(170f64.to_radians()),
        DQuat::from_rotation_z(-20f64.to_radians()),
    );
    assert!(
        close(e, DVec3::new(0.0, 0.0, -170f64.to_radians()), 1e-12),
        "{e}"
    );
    // just below 180° keeps its sign and never exceeds π
    let e = rotation_error(
        DQuat::from_rotation_x(179.9f64.to_radians()),
        DQuat::IDENTITY,
    );
    assert!(
        close(e, DVec3::new(179.9f64.to_radians(), 0.0, 0.0), 1e-12),
        "{e}"
    );
    for k in 0..400 {
        let a = -4.0 * PI + k as f64 * 0.0314;
        let n = DVec3::new(1.0, 2.0, -0.5).normalize();
        let e = rotation_error(DQuat::from_axis_angle(n, a), DQuat::IDENTITY);
        assert!(e.length() <= PI + 1e-12, "{a}: {e}");
    }
}

#[test]
fn torques_are_clamped_to_the_limit_keeping_their_direction() {
    let g = PdGains {
        kp: 100.0,
        kd: 0.0,
        tau_max: 30.0,
    };
    let q_d = DQuat::from_axis_angle(DVec3::new(0.0, 0.6, 0.8), 1.0);
    let tau = pd_torque(
        Dof::Ball,
        &g,
        q_d,
        DQuat::IDENTITY,
        DVec3::ZERO,
        DVec3::ZERO,
    );
    assert!((tau.length() - 30.0).abs() < 1e-12, "{tau}");
    assert!(close(tau, DVec3::new(0.0, 18.0, 24.0), 1e-12), "{tau}");
    // below the limit: untouched
    let small = DQuat::from_axis_angle(DVec3::X, 0.2);
    let tau = pd_torque(
        Dof::Ball,
        &g,
        small,
        DQuat::IDENTITY,
        DVec3::ZERO,
        DVec3::ZERO,
    );
    assert!(close(tau, DVec3::new(20.0, 0.0, 0.0), 1e-12), "{tau}");
    // a bad limit never amplifies
    assert_eq!(clamp_norm(DVec3::ONE, f64::NAN), DVec3::ZERO);
    assert_eq!(clamp_norm(DVec3::ONE, -1.0), DVec3::ZERO);
    let f = pd_force(
        10.0,
        1.0,
        5.0,
        DVec3::new(3.0, 4.0, 0.0),
        DVec3::ZERO,
        DVec3::ZERO,
        DVec3::ZERO,
    );
    assert!(close(f, DVec3::new(3.0, 4.0, 0.0), 1e-12), "{f}");
}

#[test]
fn damping_opposes_the_relative_velocity_and_tracks_the_desired_one() {
    let q = DQuat::from_rotation_y(0.4);
    let tau = pd_torque(Dof::Ball, &G, q, q, DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0));
    assert!(close(tau, DVec3::new(-10.0, -20.0, -30.0), 1e-12), "{tau}");
    let tau = pd_torque(
        Dof::Ball,
        &G,
        q,
        q,
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(1.0, 2.0, 3.0),
    );
    assert!(tau.length() < 1e-12);
}

#[test]
fn hinges_keep_only_the_component_along_their_axis() {
    let dof = Dof::Hinge { axis: DVec3::Z };
    let q_d = DQuat::from_rotation_z(0.3) * DQuat::from_rotation_x(0.01);
    let tau = pd_torque(
        dof,
        &G,
        q_d,
        DQuat::IDENTITY,
        DVec3::ZERO,
        DVec3::new(5.0, 0.0, 1.0),
    );
    assert_eq!(tau.x, 0.0);
    assert_eq!(tau.y, 0.0);
    // kp·0.3 (+ a second-order term of the off-axis 0.01 rad) − kd·1
    assert!((tau.z - (100.0 * 0.3 - 10.0)).abs() < 1e-3, "{tau}");
}

#[test]
fn log_and_exp_invert_each_other() {
    for k in 0..200 {
        let r =
            DVec3::new((k as f64 * 0.37).sin(), (k as f64 * 0.11).cos(), 0.3) * (k as f64 * 0.015);
        let q = exp(r);
        assert!((q.length() - 1.0).abs() < 1e-14);
        let back = log(q);
        if r.length() < PI - 1e-9 {
            assert!(close(back, r, 1e-12), "{r} -> {back}");
        }
        // glam agrees on the rotation
        let g = DQuat::from_scaled_axis(r);
        assert!(q.dot(g).abs() > 1.0 - 1e-14);
    }
    // the skeleton's slerp (libm) agrees with glam's (std math) and moves at constant speed
    let a = DQuat::from_rotation_x(0.3);
    let b = DQuat::from_euler(glam::EulerRot::ZYX, 2.0, 0.1, -0.4);
    let whole = angle(b * a.conjugate());
    for u in [0.0, 0.25, 0.5, 0.9, 1.0] {
        let q = slerp(a, b, u);
        let d = q.dot(a.slerp(b, u)).abs();
        assert!(d > 1.0 - 1e-14, "{u}: {d}");
        let part = angle(q * a.conjugate());
        assert!(
            (part - u * whole).abs() < 1e-12,
            "{u}: {part} vs {}",
            u * whole
        );
    }
}

/// A two-joint BVH: the child turns about Z at `rate` degrees per frame.
fn spinning_bvh(rate: f64, frames: usize, dt: f64) -> String {
    let mut s = String::from(
        "HIERARCHY\nROOT hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n JOINT knee\n {\n  OFFSET 0 -0.4 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 -0.4 0\n  }\n }\n}\nMOTION\n",
    );
    s += &format!("Frames: {frames}\nFrame Time: {dt}\n");
    for f in 0..frames {
        s += &format!(
            "{} 0.9 0 0 0 0 {} 0 0\n",
            0.5 * f as f64 * dt,
            rate * f as f64
        );
    }
    s
}

#[test]
fn targets_follow_the_clip_and_its_rates() {
    // 10° per frame of 0.1 s: ω = 100°/s about the parent's z; the root walks at 0.5 m/s
    let b = bvh::parse(&spinning_bvh(10.0, 11, 0.1)).unwrap();
    let r = Reference::from_bvh(&b).unwrap();
    assert_eq!(r.units.unit, "m");
    for &t in &[0.0, 0.13, 0.5, 0.77, 1.0] {
        let x = r.targets(t, false);
        let expect = DQuat::from_rotation_z((100.0 * t).to_radians());
        assert!(
            x.pose.rotation[1].dot(expect).abs() > 1.0 - 1e-14,
            "t = {t}"
        );
        assert!(
            close(x.omega[1], DVec3::new(0.0, 0.0, 100f64.to_radians()), 1e-9),
            "t = {t}: {}",
            x.omega[1]
        );
        assert!(
            close(x.velocity[0], DVec3::new(0.5, 0.0, 0.0), 1e-9),
            "t = {t}: {}",
            x.velocity[0]
        );
        assert!(x.omega[0].length() < 1e-12);
    }
    // looped: after one cycle (1 s) the root has moved 0.5 m more and the joint restarts
    let x = r.targets(1.3, true);
    assert!(
        (x.pose.translation[0].x - (0.5 + 0.15)).abs() < 1e-12,
        "{}",
        x.pose.translation[0]
    );
    assert!(
        x.pose.rotation[1]
            .dot(DQuat::from_rotation_z(30f64.to_radians()))
            .abs()
            > 1.0 - 1e-14
    );
}

#[test]
fn targets_of_the_walk_equal_the_clip_frames() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../web/public/motions/walk.bvh"
    );
    let text =
        std::fs::read_to_string(path).expect("walk.bvh (run node scripts/motion-library.mjs)");
    let b = bvh::parse(&text).unwrap();
    let clip = Clip::from_bvh(&b);
    let r = Reference::from_bvh(&b).unwrap();
    assert_eq!(r.frames(), clip.frames());
    let n = clip.skeleton.len();
    for f in 0..clip.frames() {
        let x = r.targets(f as f64 * clip.frame_time, false);
        let p = clip.pose(f);
        for j in 0..n {
            let d = x.pose.rotation[j].dot(p.rotation[j]).abs();
            assert!(d > 1.0 - 1e-12, "frame {f} joint {j}: {d}");
        }
        assert!((x.pose.translation[0] - p.translation[0]).length() < 1e-12);
        for w in &x.omega {
            assert!(w.is_finite() && w.length() < 40.0, "frame {f}: {w}");
        }
    }
    // between frames the targets are the skeleton's slerp
    let t = 3.4 * clip.frame_time;
    let (x, p) = (r.targets(t, false), clip.sample(t));
    for j in 0..n {
        assert!(x.pose.rotation[j].dot(p.rotation[j]).abs() > 1.0 - 1e-12);
    }
}

#[test]
fn gains_scale_with_the_inertia_and_the_body_mass() {
    let s = GroupScale::default();
    let d = JointGroup::Knees.defaults();
    let g = joint_gains(JointGroup::Knees, &s, 0.5, 70.0);
    assert!((g.kp - d.omega * d.omega * 0.5).abs() < 1e-12);
    assert!((g.kd - 2.0 * d.zeta * d.omega * 0.5).abs() < 1e-12);
    assert!((g.tau_max - d.tau_per_kg * 70.0).abs() < 1e-12);
    // twice the inertia: twice the gains, same natural frequency
    let g2 = joint_gains(JointGroup::Knees, &s, 1.0, 70.0);
    assert!((g2.kp / g.kp - 2.0).abs() < 1e-12 && (g2.kd / g.kd - 2.0).abs() < 1e-12);
    let half = joint_gains(
        JointGroup::Knees,
        &GroupScale {
            kp: 0.5,
            kd: 2.0,
            tau: 0.1,
        },
        0.5,
        70.0,
    );
    assert!((half.kp / g.kp - 0.5).abs() < 1e-12);
    assert!((half.kd / g.kd - 2.0).abs() < 1e-12);
    assert!((half.tau_max / g.tau_max - 0.1).abs() < 1e-12);
    for g in JointGroup::ALL {
        assert_eq!(JointGroup::parse(g.name()), Some(g));
    }
}

/// Explicit PD on one joint of inertia I (symplectic Euler, as a rigid-body engine steps):
/// the largest |θ| over `steps`.
fn explicit_run(g: &PdGains, inertia: f64, dt: f64, steps: usize) -> f64 {
    let (mut th, mut w, mut worst) = (0.01f64, 0.0f64, 0.0f64);
    for _ in 0..steps {
        let q = DQuat::from_rotation_z(th);
        let tau = pd_torque(
            Dof::Ball,
            g,
            DQuat::IDENTITY,
            q,
            DVec3::ZERO,
            DVec3::new(0.0, 0.0, w),
        );
        w += dt * tau.z / inertia;
        th += dt * w;
        worst = worst.max(th.abs());
    }
    worst
}

#[test]
fn explicit_pd_is_stable_below_its_dt_limit_and_blows_up_above() {
    let s = GroupScale::default();
    let inertia = 0.02; // a foot about the ankle
    let g = joint_gains(JointGroup::Ankles, &s, inertia, 70.0);
    let g = PdGains {
        tau_max: f64::INFINITY,
        ..g
    };
    let limit = explicit_dt_limit(&g, inertia);
    let omega = JointGroup::Ankles.defaults().omega;
    // ζ = 1: dt < 2 / (ω (1 + √2))
    assert!(
        (limit - 2.0 / (omega * (1.0 + 2f64.sqrt()))).abs() < 1e-12,
        "{limit}"
    );
    // starting 0.01 rad off: never further below the limit, past 1 rad (100×) above it
    assert!(explicit_run(&g, inertia, 0.9 * limit, 2000) <= 0.01 + 1e-12);
    assert!(explicit_run(&g, inertia, 1.1 * limit, 2000) > 1.0);
    // 10× the gains: 60 Hz is no longer stable
    let stiff = PdGains {
        kp: 100.0 * g.kp,
        kd: 10.0 * g.kd,
        ..g
    };
    assert!(explicit_dt_limit(&stiff, inertia) < 1.0 / 60.0);
    assert!(explicit_run(&stiff, inertia, 1.0 / 60.0, 600) > 1.0);
}

#[test]
fn tracking_stats_average_per_group() {
    let mut s = TrackingStats::new();
    s.begin_sample();
    s.add(JointGroup::Knees, 2.0);
    s.add(JointGroup::Knees, 4.0);
    s.add(JointGroup::Hips, 1.0);
    s.begin_sample();
    s.add(JointGroup::Knees, 6.0);
    assert_eq!(s.mean(JointGroup::Knees), Some(4.0));
    assert_eq!(s.last(JointGroup::Knees), Some(6.0));
    assert_eq!(s.max(JointGroup::Knees), Some(6.0));
    assert_eq!(s.mean(JointGroup::Hips), Some(1.0));
    assert_eq!(s.last(JointGroup::Hips), None);
    assert_eq!(s.mean(JointGroup::Neck), None);
    assert_eq!(s.mean_all(), 13.0 / 4.0);
}

mod controller {
    use super::*;
    use pantin_core::pd_tracking::controller::{BodyInfo, Controller, JointInfo};
    use pantin_core::pd_tracking::params::PdParams;
    use pantin_core::pd_tracking::JointGroup;

    fn walk() -> Reference {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../web/public/motions/walk.bvh"
        );
        let text =
            std::fs::read_to_string(path).expect("walk.bvh (run node scripts/motion-library.mjs)");
        Reference::from_bvh(&bvh::parse(&text).unwrap()).unwrap()
    }

    /// A ragdoll laid out by hand on the walk's skeleton: one body per joint at the middle of
    /// its first bone, its frame turned by a fixed A (the capsule's axis is not the joint's);
    /// knees and elbows are hinges about the joint's z.
    fn toy(r: &Reference) -> Controller {
        let s = &r.skeleton;
        let w = r.fk(&r.pose_at(0.0, true));
        let a = DQuat::from_rotation_x(0.5) * DQuat::from_rotation_z(-0.2);
        let body_of: Vec<usize> = (0..s.len()).collect();
        let bodies = (0..s.len())
            .map(|j| {
                let tip = s
                    .children(j)
                    .first()
                    .map(|&c| w.position[c])
                    .or_else(|| {
                        s.end_sites
                            .iter()
                            .position(|e| e.parent == j)
                            .map(|e| w.end_site[e])
                    })
                    .unwrap_or(w.position[j]);
                BodyInfo {
                    joint: j,
                    parent: s.joints[j].parent.map(|p| body_of[p]),
                    mass: 1.0 + j as f64,
                    inertia: DVec3::new(0.01, 0.02, 0.01),
                    position: 0.5 * (w.position[j] + tip),
                    align: a,
                    offset: w.rotation[j].conjugate() * (0.5 * (tip - w.position[j])),
                }
            })
            .collect();
        let joints = (1..s.len())
            .map(|j| {
                let name = s.joints[j].name.clone();
                let hinge = name.contains("knee") || name.contains("elbow");
                JointInfo {
                    group: if hinge {
                        JointGroup::Knees
                    } else {
                        JointGroup::Hips
                    },
                    name,
                    parent_body: s.joints[j].parent.unwrap(),
                    child_body: j,
                    // the joint's z in the parent body's frame: A⁻¹·z
                    hinge_axis: hinge.then(|| a.conjugate() * DVec3::Z),
                    anchor: w.position[j],
                }
            })
            .collect();
        Controller::new(bodies, joints, &w, &PdParams::default()).unwrap()
    }

    #[test]
    fn on_the_mocap_the_torques_and_errors_vanish() {
        let r = walk();
        let c = toy(&r);
        for &t in &[0.0, 0.37, 0.9] {
            let w = r.world_targets(t, true);
            let s = c.states_from(&w);
            let tq = c.torques(&s, &w, true);
            for (k, (tau, e)) in tq.joint.iter().zip(&tq.error).enumerate() {
                assert!(*e < 1e-7, "t {t} joint {k}: error {e}");
                let scale = c.joints[k].gains.kp.max(1e-9);
                assert!(tau.length() < 1e-5 * scale, "t {t} joint {k}: {tau}");
            }
            assert!((c.root_position(&s) - w.pose.position[0]).length() < 1e-12);
            let (f, m) = c.root_wrench(&s, &w, 10.0, 9.81, 1e-3);
            assert!(
                (f - DVec3::new(0.0, c.total_mass * 9.81, 0.0)).length() < 1e-6 * c.total_mass,
                "{f}"
            );
            assert!(m.length() < 1e-6, "{m}");
        }
    }

    #[test]
    fn a_turned_child_is_pulled_back_about_the_same_world_axis() {
        let r = walk();
        let c = toy(&r);
        let w = r.world_targets(0.2, true);
        let n = DVec3::new(0.3, -0.4, 0.87).normalize();
        let d = 1e-4;
        for (k, t) in c.joints.iter().enumerate() {
            let mut s = c.states_from(&w);
            let b = t.info.child_body;
            s[b].rotation = DQuat::from_axis_angle(n, d) * s[b].rotation;
            let tau = c.torques(&s, &w, true).joint[k];
            let kp = t.gains.kp;
            match t.dof {
                // −kp·δ·n (world): restoring, about the axis it was turned
                Dof::Ball => assert!(
                    (tau + n * (kp * d)).length() < 1e-3 * kp * d,
                    "{}: {tau}",
                    t.info.name
                ),
                // only the hinge axis part: −kp·δ·(n·a)·a with a in world
                Dof::Hinge { axis } => {
                    let rp = c.joint_rotation(t.info.parent_body, &s[t.info.parent_body]);
                    let aw = rp * axis;
                    let expect = -aw * (kp * d * n.dot(aw));
                    assert!(
                        (tau - expect).length() < 1e-3 * kp * d,
                        "{}: {tau} vs {expect}",
                        t.info.name
                    );
                }
            }
        }
    }

    #[test]
    fn gains_follow_the_inertia_of_what_a_joint_moves() {
        let r = walk();
        let c = toy(&r);
        let by = |n: &str| c.joints.iter().find(|t| t.info.name == n).unwrap();
        // the hip carries thigh + shin + foot, the knee shin + foot, the ankle the foot
        let (hip, knee, ankle) = (by("right_hip"), by("right_knee"), by("right_ankle"));
        assert!(hip.inertia > knee.inertia && knee.inertia > ankle.inertia);
        let w2 = JointGroup::Hips.defaults().omega.powi(2);
        assert!((hip.gains.kp - w2 * hip.inertia).abs() < 1e-9);
        assert!(matches!(knee.dof, Dof::Hinge { .. }));
        // the hinge axis comes back to the joint's z in the parent joint's frame
        if let Dof::Hinge { axis } = knee.dof {
            assert!((axis - DVec3::Z).length() < 1e-12, "{axis}");
        }
    }
}
