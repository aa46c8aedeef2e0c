//! The Whipple bicycle with a leaning rider (Moore 2012, "Leaning rider
//! extension"): the four bodies and a fifth, the rider's upper body G, on a
//! hinge of the rear frame B that is horizontal (along x) in the reference
//! configuration, with a spring k_r, a damper c_r and the rider's lean
//! torque T_r. B is the rear frame without the upper body.

use super::whipple::{BODIES, JOINTS, WHEELS};
use super::{Axis, Body, Inertia, Joint, Model, Quantity};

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
    quantities: &QUANTITIES,
};

const fn q(
    symbol: &'static str,
    latex: &'static str,
    meaning: &'static str,
    unit: &'static str,
) -> Quantity {
    Quantity {
        symbol,
        latex,
        meaning,
        unit,
    }
}

/// G's and the joint's parameters.
pub const QUANTITIES: [Quantity; 11] = [
    q("m_G", "m_G", "upper body mass", "kg"),
    q("x_G", "x_G", "upper body mass centre, x", "m"),
    q("z_G", "z_G", "upper body mass centre, z", "m"),
    q(
        "I_Gxx",
        "I_{Gxx}",
        "upper body inertia about its mass centre, xx",
        "kg m^2",
    ),
    q(
        "I_Gyy",
        "I_{Gyy}",
        "upper body inertia about its mass centre, yy",
        "kg m^2",
    ),
    q(
        "I_Gzz",
        "I_{Gzz}",
        "upper body inertia about its mass centre, zz",
        "kg m^2",
    ),
    q(
        "I_Gxz",
        "I_{Gxz}",
        "upper body inertia about its mass centre, xz",
        "kg m^2",
    ),
    q("x_J", "x_J", "lean hinge point, x", "m"),
    q("z_J", "z_J", "lean hinge point, z", "m"),
    q("k_r", "k_r", "lean joint stiffness", "N m/rad"),
    q("c_r", "c_r", "lean joint damping", "N m s/rad"),
];
