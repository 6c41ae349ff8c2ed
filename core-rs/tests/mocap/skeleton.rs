//! Skeleton and clip: Euler ↔ quaternion in every order, FK by hand, slerp sampling,
//! retiming and root motion.

use glam::{DQuat, DVec3};
use pantin_core::common::bvh::{self, Channel};
use pantin_core::common::skeleton::{euler_angles, slerp, Clip, Skeleton};

const ORDERS: [[Channel; 3]; 6] = {
    use Channel::*;
    [
        [Xrotation, Yrotation, Zrotation],
        [Xrotation, Zrotation, Yrotation],
        [Yrotation, Xrotation, Zrotation],
        [Yrotation, Zrotation, Xrotation],
        [Zrotation, Xrotation, Yrotation],
        [Zrotation, Yrotation, Xrotation],
    ]
};

fn rot(c: Channel, deg: f64) -> DQuat {
    let a = deg.to_radians();
    match c.axis() {
        0 => DQuat::from_rotation_x(a),
        1 => DQuat::from_rotation_y(a),
        _ => DQuat::from_rotation_z(a),
    }
}

fn same_rotation(a: DQuat, b: DQuat) -> f64 {
    // angle between them (rad), sign-independent
    2.0 * a.dot(b).abs().min(1.0).acos()
}

#[test]
fn euler_angles_invert_the_product_in_every_order() {
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 360.0 - 180.0
    };
    for order in ORDERS {
        for k in 0..500 {
            // include the gimbal-lock middle angles ±90°
            let mid = if k % 50 == 0 {
                90.0
            } else if k % 50 == 1 {
                -90.0
            } else {
                rnd() / 2.0
            };
            let ang = [rnd(), mid, rnd()];
            let q = rot(order[0], ang[0]) * rot(order[1], ang[1]) * rot(order[2], ang[2]);
            let back = euler_angles(&order, q);
            let q2 = rot(order[0], back[0]) * rot(order[1], back[1]) * rot(order[2], back[2]);
            let err = same_rotation(q, q2);
            assert!(err < 1e-7, "{order:?} {ang:?} -> {back:?}: {err} rad");
        }
    }
    // one axis
    let q = rot(Channel::Zrotation, 123.0);
    let a = euler_angles(&[Channel::Zrotation], q);
    assert!((a[0] - 123.0).abs() < 1e-9);
}

/// A 3-joint chain along +Y, hinged about Z at the root and the middle joint.
fn chain() -> Clip {
    let t = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\nJOINT m\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\nJOINT t\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}\n}\nMOTION\nFrames: 3\nFrame Time: 0.5\n0 0 0 0 0 0 0 0\n1 0 0 90 0 0 0 0\n2 0 0 90 0 0 -90 0\n";
    Clip::from_bvh(&bvh::parse(t).unwrap())
}

#[test]
fn fk_by_hand() {
    let c = chain();
    let w = c.fk(1);
    // root turned 90° about z: +Y → −X
    let want = [
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(-1.0, 0.0, 0.0),
    ];
    for (p, q) in w.position.iter().zip(want) {
        assert!((*p - q).length() < 1e-12, "{p} vs {q}");
    }
    assert!((w.end_site[0] - DVec3::new(-2.0, 0.0, 0.0)).length() < 1e-12);
    // frame 2: the middle joint turns back by −90°: the rest of the chain points +Y again
    let w = c.fk(2);
    assert!(
        (w.end_site[0] - DVec3::new(1.0, 2.0, 0.0)).length() < 1e-12,
        "{}",
        w.end_site[0]
    );
    assert!(same_rotation(w.rotation[1], DQuat::IDENTITY) < 1e-12);
}

#[test]
fn sampling_between_frames_is_slerp_and_lerp() {
    let c = chain();
    assert_eq!(c.frames(), 3);
    assert!((c.duration() - 1.0).abs() < 1e-15);
    let p = c.sample(0.25); // half-way between frames 0 and 1
    assert!((p.translation[0] - DVec3::new(0.5, 0.0, 0.0)).length() < 1e-12);
    assert!(same_rotation(p.rotation[0], DQuat::from_rotation_z(45f64.to_radians())) < 1e-12);
    // clamped outside [0, duration]
    assert_eq!(c.sample(-3.0), c.pose(0));
    assert_eq!(c.sample(99.0), c.pose(2));
    // slerp keeps unit length and takes the short arc
    let a = DQuat::from_rotation_y(0.1);
    let b = -DQuat::from_rotation_y(0.3);
    let m = slerp(a, b, 0.5);
    assert!(same_rotation(m, DQuat::from_rotation_y(0.2)) < 1e-12);
    assert!((m.length() - 1.0).abs() < 1e-12);
}

#[test]
fn retiming_keeps_the_motion() {
    let c = chain();
    let fine = c.retime(0.125).unwrap();
    assert_eq!(fine.frames(), 9);
    assert!((fine.duration() - c.duration()).abs() < 1e-12);
    for f in 0..3 {
        let (a, b) = (c.fk(f), fine.fk(4 * f));
        for (p, q) in a.position.iter().zip(&b.position) {
            assert!((*p - *q).length() < 1e-12);
        }
    }
    assert!(c.retime(0.0).is_err());
    assert!(c.retime(f64::NAN).is_err());
    // and it writes back to BVH at the new rate
    let b = fine.to_bvh();
    assert_eq!(b.frames, 9);
    assert_eq!(b.frame_time, 0.125);
}

#[test]
fn looping_adds_the_root_displacement_of_each_cycle() {
    let c = chain();
    assert_eq!(c.root_displacement(), DVec3::new(2.0, 0.0, 0.0));
    let p = c.sample_looped(2.25, 1); // two cycles and a quarter
    assert!(
        (p.translation[0].x - (4.0 + 0.5)).abs() < 1e-12,
        "{}",
        p.translation[0]
    );
    assert_eq!(c.root_trajectory().len(), 3);
}

#[test]
fn bones_and_children() {
    let s: &Skeleton = &chain().skeleton;
    assert_eq!(s.children(0), vec![1]);
    assert_eq!(s.find("t"), Some(2));
    assert_eq!(s.bones().len(), 3);
    assert_eq!(s.joints[1].rotation_dofs(), 1);
    assert!(s.joints[0].has_position());
}

#[test]
fn a_clip_built_a_slice_at_a_time_equals_one_built_at_once() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../web/public/motions/walk.bvh"
    ))
    .expect("web/public/motions/walk.bvh (node scripts/motion-library.mjs)");
    let b = bvh::parse(&text).unwrap();
    let whole = Clip::from_bvh(&b);
    let mut sliced = Clip::empty_for(&b);
    assert_eq!(sliced.frames(), 0);
    let mut added = Vec::new();
    loop {
        let n = sliced.push_bvh_frames(&b, 7);
        if n == 0 {
            break;
        }
        added.push(n);
    }
    assert_eq!(added.iter().sum::<usize>(), b.frames);
    assert!(added[..added.len() - 1].iter().all(|&n| n == 7));
    assert_eq!(sliced, whole);
}
