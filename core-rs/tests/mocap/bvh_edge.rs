//! BVH parser edge cases on small hand-written files: the flavours of issue 5 and the error
//! messages (line, column) of bad input.

use pantin_core::common::bvh::{self, BvhStream, Channel};
use pantin_core::common::skeleton::Clip;

/// A root with position channels, one child with a given rotation order, an End Site.
fn two_joint(order: &str, values: &str) -> String {
    format!(
        "HIERARCHY\nROOT Hips\n{{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n  JOINT Arm\n  {{\n    OFFSET 1 0 0\n    CHANNELS 3 {order}\n    End Site\n    {{\n      OFFSET 0 1 0\n    }}\n  }}\n}}\nMOTION\nFrames: 1\nFrame Time: 0.04\n{values}\n"
    )
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() < 1e-12)
}

#[test]
fn channel_order_is_the_order_of_the_product() {
    // Arm: Z 90° then X 90°: R = Rz(90) Rx(90). End offset (0,1,0): Rx(90) → (0,0,1), Rz(90) keeps z.
    let b = bvh::parse(&two_joint(
        "Zrotation Xrotation Yrotation",
        "0 0 0 0 0 0 90 90 0",
    ))
    .unwrap();
    let w = Clip::from_bvh(&b).fk(0);
    assert!(
        close(w.end_site[0].to_array(), [1.0, 0.0, 1.0]),
        "{:?}",
        w.end_site[0]
    );
    // X 90° then Z 90°: R = Rx(90) Rz(90): Rz(90)(0,1,0) = (−1,0,0), Rx keeps x.
    let b = bvh::parse(&two_joint(
        "Xrotation Zrotation Yrotation",
        "0 0 0 0 0 0 90 90 0",
    ))
    .unwrap();
    let w = Clip::from_bvh(&b).fk(0);
    assert!(
        close(w.end_site[0].to_array(), [0.0, 0.0, 0.0]),
        "{:?}",
        w.end_site[0]
    );
}

#[test]
fn root_rotation_before_position_and_positions_on_any_joint() {
    let text = "HIERARCHY\r\nROOT Hips\r\n{\r\n\tOFFSET 5 5 5\r\n\tCHANNELS 6 Yrotation Xrotation Zrotation Xposition Yposition Zposition\r\n\tJOINT spine.001\r\n\t{\r\n\t\tOFFSET 0 2 0\r\n\t\tCHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\r\n\t}\r\n}\r\nMOTION\r\nFrames: 1\r\nFrame Time: 1E-2\r\n90 0 0 1.5e0 2 3 0 7 0 0 0 0\r\n";
    let b = bvh::parse(text).unwrap();
    assert_eq!(
        b.joints[0].channels[..2],
        [Channel::Yrotation, Channel::Xrotation]
    );
    assert_eq!(b.frame_time, 0.01);
    let w = Clip::from_bvh(&b).fk(0);
    // position channels replace the offset: the root is at (1.5, 2, 3), not (6.5, 7, 8)
    assert!(close(w.position[0].to_array(), [1.5, 2.0, 3.0]));
    // child: translation (0, 7, 0) (its Yposition replaces offset y), rotated by Ry(90): y stays
    assert!(
        close(w.position[1].to_array(), [1.5, 9.0, 3.0]),
        "{:?}",
        w.position[1]
    );
    assert_eq!(b.joints[1].name, "spine.001");
}

#[test]
fn no_end_site_no_trailing_newline_and_named_end_sites() {
    let text = "HIERARCHY\nROOT a:b\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\nJOINT c\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\nEnd Site tip\n{\nOFFSET 0 1 0\n}\n}\nJOINT d\n{\nOFFSET 1 0 0\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.5\n0 0 0 90\n\t0 0 0 -90";
    let b = bvh::parse(text).unwrap();
    assert_eq!(b.joints.len(), 3);
    assert_eq!(b.end_sites.len(), 1);
    assert_eq!(b.frames, 2);
    assert_eq!(b.joints[0].name, "a:b");
    assert!(b.joints[2].channels.is_empty());
    let w = Clip::from_bvh(&b).fk(1);
    assert!(
        close(w.end_site[0].to_array(), [1.0, 1.0, 0.0]),
        "{:?}",
        w.end_site[0]
    );
}

#[test]
fn header_frame_count_mismatches_warn_and_keep_what_the_header_says() {
    let extra = two_joint(
        "Zrotation Xrotation Yrotation",
        "0 0 0 0 0 0 1 2 3\n0 0 0 0 0 0 4 5 6",
    );
    let b = bvh::parse(&extra).unwrap();
    assert_eq!(b.frames, 1);
    assert_eq!(b.frame(0)[6], 1.0);
    assert_eq!(b.warnings.len(), 1);
    assert!(
        b.warnings[0].message.contains("after the 1 frames"),
        "{:?}",
        b.warnings
    );

    let missing = two_joint("Zrotation Xrotation Yrotation", "0 0 0 0 0 0 1 2 3")
        .replace("Frames: 1", "Frames: 3");
    let b = bvh::parse(&missing).unwrap();
    assert_eq!(b.frames, 1);
    assert!(b.warnings[0]
        .message
        .contains("announces 3 frames but the file has 1"));

    let truncated = two_joint(
        "Zrotation Xrotation Yrotation",
        "0 0 0 0 0 0 1 2 3\n0 0 0 0 0",
    )
    .replace("Frames: 1", "Frames: 2");
    let b = bvh::parse(&truncated).unwrap();
    assert_eq!(b.frames, 1);
    assert!(
        b.warnings.iter().any(|w| w.message.contains("truncated")),
        "{:?}",
        b.warnings
    );
}

fn error_of(text: &str) -> (usize, usize, String) {
    let e = bvh::parse(text).expect_err("must fail");
    (e.line, e.column, e.message)
}

#[test]
fn errors_give_line_and_column() {
    let good = two_joint("Zrotation Xrotation Yrotation", "0 0 0 0 0 0 1 2 3");
    // a bad number in the data: line 19, the 8th value at column 15
    let (l, c, m) = error_of(&good.replace("0 0 0 0 0 0 1 2 3", "0 0 0 0 0 0 1 x 3"));
    assert_eq!((l, c), (19, 15), "{m}");
    assert!(m.contains("'x'"));
    // NaN is reported with its frame, joint and channel
    let (l, c, m) = error_of(&good.replace("0 0 0 0 0 0 1 2 3", "0 0 0 0 0 0 1 NaN 3"));
    assert_eq!((l, c), (19, 15));
    assert!(
        m.contains("frame 0") && m.contains("'Arm'") && m.contains("Xrotation"),
        "{m}"
    );
    // too many values
    let (l, c, _) = error_of(&good.replace("0 0 0 0 0 0 1 2 3", "0 0 0 0 0 0 1 2 3 4"));
    assert_eq!((l, c), (19, 19));
    // a short line followed by more data
    let two = good
        .replace("Frames: 1", "Frames: 2")
        .replace("0 0 0 0 0 0 1 2 3", "0 0 0 0 0 0 1 2\n0 0 0 0 0 0 1 2 3");
    let (l, _, m) = error_of(&two);
    assert_eq!(l, 19, "{m}");
    // unknown channel, at its column
    let (l, c, m) = error_of(&two_joint(
        "Zrotation Wrotation Yrotation",
        "0 0 0 0 0 0 1 2 3",
    ));
    assert_eq!((l, c), (9, 26), "{m}");
    // unbalanced braces
    let (l, _, m) = error_of(&good.replacen("  }\n}\n", "  }\n", 1));
    assert!(m.contains("unbalanced"), "{m}");
    assert_eq!(l, 15);
    // missing OFFSET
    let (_, _, m) = error_of(&good.replace("    OFFSET 1 0 0\n", ""));
    assert!(m.contains("no OFFSET"), "{m}");
    // bad frame time and frame count
    let (l, _, _) = error_of(&good.replace("Frame Time: 0.04", "Frame Time: -1"));
    assert_eq!(l, 18);
    let (l, c, _) = error_of(&good.replace("Frames: 1", "Frames: many"));
    assert_eq!((l, c), (17, 9));
    // empty input and hierarchy only
    assert!(error_of("").2.contains("empty"));
    assert!(error_of("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n}\n")
        .2
        .contains("before its MOTION"));
    assert!(error_of("HIERARCHY\nMOTION\n").2.contains("no ROOT"));
}

#[test]
fn chunks_split_anywhere_give_the_one_shot_result() {
    let text = two_joint("Yrotation Zrotation Xrotation", "0 1 2 3 4 5 6 7 8")
        .replace("\n", "\r\n")
        .replace("Frames: 1", "Frames: 2")
        + "9 8 7 6 5 4 3 2 1\r\n";
    let whole = bvh::parse(&text).unwrap();
    for cut in 0..=text.len() {
        for step in [1usize, 3, 17] {
            let mut s = BvhStream::new();
            let mut at = 0;
            // first piece ends at `cut`, then pieces of `step` bytes
            let mut ends = vec![cut];
            while *ends.last().unwrap() < text.len() {
                ends.push((ends.last().unwrap() + step).min(text.len()));
            }
            for e in ends {
                s.push(&text[at..e]).unwrap();
                at = e;
            }
            assert_eq!(s.finish().unwrap(), whole, "cut {cut}, step {step}");
        }
    }
}

#[test]
fn deep_nesting_does_not_overflow_the_stack() {
    let n = 20_000;
    let mut t = String::from("HIERARCHY\n");
    for i in 0..n {
        t.push_str(if i == 0 {
            "ROOT j0\n{\nOFFSET 0 1 0\n"
        } else {
            "JOINT j\n{\nOFFSET 0 1 0\n"
        });
    }
    for _ in 0..n {
        t.push_str("}\n");
    }
    t.push_str("MOTION\nFrames: 1\nFrame Time: 1\n\n");
    // no channels: the one frame is empty, so 'no frame data' is not an error here
    let b = bvh::parse(&t).unwrap();
    assert_eq!(b.joints.len(), n);
    let w = Clip::from_bvh(&b)
        .skeleton
        .fk(&Clip::from_bvh(&b).skeleton.rest_pose());
    assert_eq!(w.position[n - 1].y, n as f64);
    // and the writer handles it too
    assert_eq!(bvh::parse(&b.to_text()).unwrap().joints.len(), n);
}

#[test]
fn motion_checked_a_chunk_at_a_time_names_the_same_frame_and_joint() {
    // 9 channels a frame: Hips 0..6, Arm 6..9. A NaN at frame 2, channel 7 (Arm).
    let b = bvh::parse(&two_joint(
        "Zrotation Xrotation Yrotation",
        "0 0 0 0 0 0 0 0 0",
    ))
    .unwrap();
    let mut motion = vec![0.0; 9 * 4];
    motion[2 * 9 + 7] = f64::NAN;
    let whole = b.clone().set_motion(motion.clone()).unwrap_err();
    assert_eq!(whole, "non-finite value at frame 2, joint 'Arm'");
    // the builder's way: chunks of 5 values, each with its offset in the motion
    let first = motion
        .chunks(5)
        .enumerate()
        .find_map(|(k, c)| b.check_finite(c, 5 * k).err());
    assert_eq!(first.as_deref(), Some(whole.as_str()));
    // the root's channels (frame 3, channel 1: Hips)
    let mut m2 = vec![0.0; 9 * 4];
    m2[3 * 9 + 1] = f64::INFINITY;
    assert_eq!(
        b.check_finite(&m2[27..], 27).unwrap_err(),
        "non-finite value at frame 3, joint 'Hips'"
    );
    assert!(b.check_finite(&motion[..20], 0).is_ok());
    assert_eq!(
        b.check_whole_frames(35).unwrap_err(),
        "35 motion values do not make whole frames of 9 channels"
    );
    assert!(b.check_whole_frames(36).is_ok());
}
