//! The paper's planar biped (§7) as an articulated [`Model`] of the articulated chapter: a
//! floating base made of two massless prismatic joints (x, then y) carrying the trunk on a
//! hinge at the hip, and two legs of three hinges (hip, knee, ankle), every hinge about z.
//!
//! World: x forward (the walking direction), y up, z out of the sagittal plane, so a positive
//! angle turns counter-clockwise seen from +z: a thigh swings forward, the trunk leans back, a
//! foot's toe goes up, and a negative knee angle bends the knee — the paper's signs.
//!
//! Links (the paper's masses and lengths): trunk 70 kg, 0.48 m; thighs 5 kg, 0.45 m; shanks
//! 4 kg, 0.45 m; feet 1 kg, 0.20 m. Inertias (our choice; the paper gives none): the trunk,
//! thighs and shanks are uniform thin rods (m l² / 12 about the centre), each foot a uniform
//! box 0.20 m × [`FOOT_HEIGHT`] (m (l² + h²) / 12), its ankle on its top face
//! [`HEEL`] m from the heel.

use glam::{DMat3, DVec3};

use crate::articulated::model::{Body, Joint, Model};

pub const TRUNK_MASS: f64 = 70.0;
pub const TRUNK_LENGTH: f64 = 0.48;
pub const THIGH_MASS: f64 = 5.0;
pub const THIGH_LENGTH: f64 = 0.45;
pub const SHANK_MASS: f64 = 4.0;
pub const SHANK_LENGTH: f64 = 0.45;
pub const FOOT_MASS: f64 = 1.0;
pub const FOOT_LENGTH: f64 = 0.20;
/// Height of the foot box: the ankle is this far above the sole (our choice).
pub const FOOT_HEIGHT: f64 = 0.05;
/// The ankle's distance from the heel along the foot (our choice).
pub const HEEL: f64 = 0.05;

/// Coordinates (`q` and `q̇` alike, one each): base x, base y (the hip), trunk angle (world),
/// then per leg (A, then B) the hip, knee and ankle angles.
pub const X: usize = 0;
pub const Y: usize = 1;
pub const TRUNK: usize = 2;
/// First coordinate of leg `l` (0: A, the right leg, stance in state 0; 1: B): hip, knee, ankle.
pub const fn leg(l: usize) -> usize {
    3 + 3 * l
}
pub const NQ: usize = 9;
/// Body index of the trunk and of leg `l`'s thigh (+1 shank, +2 foot).
pub const TRUNK_BODY: usize = 2;
pub const fn thigh_body(l: usize) -> usize {
    3 + 3 * l
}

/// Names of the six actuated joints, in coordinate order (3..9).
pub const JOINT_NAMES: [&str; 6] = ["hip_a", "knee_a", "ankle_a", "hip_b", "knee_b", "ankle_b"];

fn rod(m: f64, l: f64) -> DMat3 {
    DMat3::from_diagonal(DVec3::splat(m * l * l / 12.0))
}

/// The biped's model (gravity `g`, m/s²).
pub fn model(g: f64) -> Model {
    let hinge = Joint::Hinge(DVec3::Z);
    let body = |name: &str, parent, joint, origin: DVec3, mass, com: DVec3, inertia, shape| Body {
        name: name.to_string(),
        parent: Some(parent),
        joint,
        origin,
        tree: DMat3::IDENTITY,
        mass,
        com,
        inertia,
        q_index: 0,
        v_index: 0,
        shape,
    };
    let down = |l: f64| DVec3::new(0.0, -l, 0.0);
    let mut bodies = vec![
        Body {
            name: "slide_x".into(),
            parent: None,
            joint: Joint::Prismatic(DVec3::X),
            origin: DVec3::ZERO,
            tree: DMat3::IDENTITY,
            mass: 0.0,
            com: DVec3::ZERO,
            inertia: DMat3::ZERO,
            q_index: 0,
            v_index: 0,
            shape: (DVec3::ZERO, DVec3::ZERO, 0.0),
        },
        body(
            "slide_y",
            0,
            Joint::Prismatic(DVec3::Y),
            DVec3::ZERO,
            0.0,
            DVec3::ZERO,
            DMat3::ZERO,
            (DVec3::ZERO, DVec3::ZERO, 0.0),
        ),
        body(
            "trunk",
            1,
            hinge,
            DVec3::ZERO,
            TRUNK_MASS,
            DVec3::new(0.0, 0.5 * TRUNK_LENGTH, 0.0),
            rod(TRUNK_MASS, TRUNK_LENGTH),
            (DVec3::ZERO, DVec3::new(0.0, TRUNK_LENGTH, 0.0), 0.1),
        ),
    ];
    let fc = DVec3::new(0.5 * FOOT_LENGTH - HEEL, -0.5 * FOOT_HEIGHT, 0.0);
    let fi = DMat3::from_diagonal(DVec3::splat(
        FOOT_MASS * (FOOT_LENGTH * FOOT_LENGTH + FOOT_HEIGHT * FOOT_HEIGHT) / 12.0,
    ));
    for side in ["a", "b"] {
        let t = bodies.len();
        bodies.push(body(
            &format!("thigh_{side}"),
            TRUNK_BODY,
            hinge,
            DVec3::ZERO,
            THIGH_MASS,
            down(0.5 * THIGH_LENGTH),
            rod(THIGH_MASS, THIGH_LENGTH),
            (DVec3::ZERO, down(THIGH_LENGTH), 0.05),
        ));
        bodies.push(body(
            &format!("shank_{side}"),
            t,
            hinge,
            down(THIGH_LENGTH),
            SHANK_MASS,
            down(0.5 * SHANK_LENGTH),
            rod(SHANK_MASS, SHANK_LENGTH),
            (DVec3::ZERO, down(SHANK_LENGTH), 0.04),
        ));
        bodies.push(body(
            &format!("foot_{side}"),
            t + 1,
            hinge,
            down(SHANK_LENGTH),
            FOOT_MASS,
            fc,
            fi,
            (
                DVec3::new(-HEEL, -0.5 * FOOT_HEIGHT, 0.0),
                DVec3::new(FOOT_LENGTH - HEEL, -0.5 * FOOT_HEIGHT, 0.0),
                0.5 * FOOT_HEIGHT,
            ),
        ));
    }
    Model::new(
        bodies,
        DVec3::new(0.0, -g, 0.0),
        "simbicon biped 2d".to_string(),
    )
}

/// The planar kinematics the controller and the contacts read (computed in 2D from `q`, `q̇`,
/// and checked against the articulated chapter's forward kinematics in the tests).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Kin {
    /// World angles: trunk, and per leg thigh, shank, foot.
    pub trunk: f64,
    pub link: [[f64; 3]; 2],
    /// Their rates.
    pub trunk_w: f64,
    pub link_w: [[f64; 3]; 2],
    /// Hip, knees and ankles.
    pub hip: [f64; 2],
    pub knee: [[f64; 2]; 2],
    pub ankle: [[f64; 2]; 2],
    /// Heel and toe (sole corners) of each foot, and their velocities.
    pub sole: [[[f64; 2]; 2]; 2],
    pub sole_v: [[[f64; 2]; 2]; 2],
    /// Centre of mass and its velocity.
    pub com: [f64; 2],
    pub com_v: [f64; 2],
    /// sin and cos of the trunk's and each foot's world angle.
    pub trunk_sc: [f64; 2],
    pub foot_sc: [[f64; 2]; 2],
}

/// `[sin, cos]` of every coordinate that is an angle (the trunk's world angle, then each leg's
/// hip, knee and ankle: coordinates 2..9; the base's x and y get `[0, 1]`), the one `sincos`
/// per hinge of a step, which [`kinematics_sc`] and the planar ABA share.
pub fn joint_sincos(q: &[f64]) -> [[f64; 2]; NQ] {
    let mut sc = [[0.0, 1.0]; NQ];
    for (k, x) in sc.iter_mut().enumerate().skip(TRUNK) {
        let (s, c) = libm::sincos(q[k]);
        *x = [s, c];
    }
    sc
}

/// Planar forward kinematics of the biped.
pub fn kinematics(q: &[f64], qd: &[f64]) -> Kin {
    kinematics_sc(q, qd, &joint_sincos(q))
}

/// [`kinematics`] from the coordinates' sines and cosines ([`joint_sincos`]): the links'
/// world angles are sums of joint angles, their sines and cosines are composed by the
/// angle-sum formulas.
pub fn kinematics_sc(q: &[f64], qd: &[f64], sc: &[[f64; 2]; NQ]) -> Kin {
    let mut k = Kin {
        trunk: q[TRUNK],
        trunk_w: qd[TRUNK],
        hip: [q[X], q[Y]],
        ..Kin::default()
    };
    let hv = [qd[X], qd[Y]];
    let [st, ct] = sc[TRUNK];
    k.trunk_sc = [st, ct];
    let total = TRUNK_MASS + 2.0 * (THIGH_MASS + SHANK_MASS + FOOT_MASS);
    // trunk centre: hip + (L/2)(−sin, cos)
    let h = 0.5 * TRUNK_LENGTH;
    let mut mc = [TRUNK_MASS * (q[X] - h * st), TRUNK_MASS * (q[Y] + h * ct)];
    let mut mv = [
        TRUNK_MASS * (hv[0] - h * ct * qd[TRUNK]),
        TRUNK_MASS * (hv[1] - h * st * qd[TRUNK]),
    ];
    for l in 0..2 {
        let j = leg(l);
        let a_th = q[TRUNK] + q[j];
        let a_sh = a_th + q[j + 1];
        let a_ft = a_sh + q[j + 2];
        let w_th = qd[TRUNK] + qd[j];
        let w_sh = w_th + qd[j + 1];
        let w_ft = w_sh + qd[j + 2];
        k.link[l] = [a_th, a_sh, a_ft];
        k.link_w[l] = [w_th, w_sh, w_ft];
        // sin (a + b) = sin a cos b + cos a sin b, cos (a + b) = cos a cos b − sin a sin b
        let add = |[sa, ca]: [f64; 2], [sb, cb]: [f64; 2]| [sa * cb + ca * sb, ca * cb - sa * sb];
        let [s1, c1] = add([st, ct], sc[j]);
        let [s2, c2] = add([s1, c1], sc[j + 1]);
        let [s3, c3] = add([s2, c2], sc[j + 2]);
        k.foot_sc[l] = [s3, c3];
        // u(a) = (sin a, −cos a) points down the link; du/dt = ȧ (cos a, sin a)
        let knee = [q[X] + THIGH_LENGTH * s1, q[Y] - THIGH_LENGTH * c1];
        let knee_v = [
            hv[0] + THIGH_LENGTH * c1 * w_th,
            hv[1] + THIGH_LENGTH * s1 * w_th,
        ];
        let ankle = [knee[0] + SHANK_LENGTH * s2, knee[1] - SHANK_LENGTH * c2];
        let ankle_v = [
            knee_v[0] + SHANK_LENGTH * c2 * w_sh,
            knee_v[1] + SHANK_LENGTH * s2 * w_sh,
        ];
        k.knee[l] = knee;
        k.ankle[l] = ankle;
        // foot frame: forward f = (cos, sin), down u = (sin, −cos); df/dt = −ȧ u, du/dt = ȧ f
        let point = |along: f64, below: f64| {
            let p = [
                ankle[0] + along * c3 + below * s3,
                ankle[1] + along * s3 - below * c3,
            ];
            let v = [
                ankle_v[0] + w_ft * (-along * s3 + below * c3),
                ankle_v[1] + w_ft * (along * c3 + below * s3),
            ];
            (p, v)
        };
        let (heel, heel_v) = point(-HEEL, FOOT_HEIGHT);
        let (toe, toe_v) = point(FOOT_LENGTH - HEEL, FOOT_HEIGHT);
        k.sole[l] = [heel, toe];
        k.sole_v[l] = [heel_v, toe_v];
        let (fcm, fcm_v) = point(0.5 * FOOT_LENGTH - HEEL, 0.5 * FOOT_HEIGHT);
        let th = 0.5 * THIGH_LENGTH;
        let sh = 0.5 * SHANK_LENGTH;
        mc[0] +=
            THIGH_MASS * (q[X] + th * s1) + SHANK_MASS * (knee[0] + sh * s2) + FOOT_MASS * fcm[0];
        mc[1] +=
            THIGH_MASS * (q[Y] - th * c1) + SHANK_MASS * (knee[1] - sh * c2) + FOOT_MASS * fcm[1];
        mv[0] += THIGH_MASS * (hv[0] + th * c1 * w_th)
            + SHANK_MASS * (knee_v[0] + sh * c2 * w_sh)
            + FOOT_MASS * fcm_v[0];
        mv[1] += THIGH_MASS * (hv[1] + th * s1 * w_th)
            + SHANK_MASS * (knee_v[1] + sh * s2 * w_sh)
            + FOOT_MASS * fcm_v[1];
    }
    k.com = [mc[0] / total, mc[1] / total];
    k.com_v = [mv[0] / total, mv[1] / total];
    k
}
