//! The Whipple bicycle with a leaning rider (Moore 2012, "Leaning rider
//! extension"): the four bodies and a fifth, the rider's upper body G, on a
//! hinge of the rear frame B that is horizontal (along x) in the reference
//! configuration, with a spring k_r, a damper c_r and the rider's lean
//! torque T_r. B is the rear frame without the upper body.

use super::whipple::{BODIES, JOINTS, WHEELS};
use super::{Axis, Body, Inertia, Joint, Model};

pub const UPPER_BODY: Body = Body {
    letter: "G",
    name: "rider's upper body G",
    mass: "m_G",
    centre: ["x_G", "z_G"],
    inertia: Inertia::Frame {
        xx: "I_Gxx",
        yy: "I_Gyy",
        zz: "I_Gzz",
        xz: "I_Gxz",
    },
};

pub const LEAN_JOINT: Joint = Joint {
    parent: "B",
    child: "G",
    axis: Axis::X,
    through: ["x_J", "z_J"],
    coordinate: "phi_r",
    torque: Some("T_r"),
    stiffness: Some("k_r"),
    damping: Some("c_r"),
};

pub const MODEL: Model = Model {
    name: "leaning-rider bicycle",
    bodies: &[BODIES[0], BODIES[1], BODIES[2], BODIES[3], UPPER_BODY],
    joints: &[JOINTS[0], JOINTS[1], JOINTS[2], LEAN_JOINT],
    wheels: &WHEELS,
    base: "B",
    lean_torque: "T_phi",
};
