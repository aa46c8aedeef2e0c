//! The Whipple bicycle (Meijaard et al. 2007): the rear wheel R, the rear
//! frame B, the front frame H and the front wheel F, in the symbols of
//! Table 1.

use super::{Axis, Body, Inertia, Joint, Model, Wheel};

/// R, B, H, F, in this order everywhere.
pub const BODIES: [Body; 4] = [
    Body {
        letter: "R",
        name: "rear wheel R",
        mass: "m_R",
        centre: ["0", "-r_R"],
        inertia: Inertia::Wheel {
            xx: "I_Rxx",
            yy: "I_Ryy",
        },
    },
    Body {
        letter: "B",
        name: "rear frame B",
        mass: "m_B",
        centre: ["x_B", "z_B"],
        inertia: Inertia::Frame {
            xx: "I_Bxx",
            yy: "I_Byy",
            zz: "I_Bzz",
            xz: "I_Bxz",
        },
    },
    Body {
        letter: "H",
        name: "front frame H",
        mass: "m_H",
        centre: ["x_H", "z_H"],
        inertia: Inertia::Frame {
            xx: "I_Hxx",
            yy: "I_Hyy",
            zz: "I_Hzz",
            xz: "I_Hxz",
        },
    },
    Body {
        letter: "F",
        name: "front wheel F",
        mass: "m_F",
        centre: ["w", "-r_F"],
        inertia: Inertia::Wheel {
            xx: "I_Fxx",
            yy: "I_Fyy",
        },
    },
];

/// The rear hub, the steer joint (the axis meets the ground a trail c
/// ahead of the front contact) and the front hub.
pub const JOINTS: [Joint; 3] = [
    Joint {
        parent: "B",
        child: "R",
        axis: Axis::Y,
        through: ["0", "-r_R"],
        coordinate: "theta_R",
        torque: None,
        stiffness: None,
        damping: None,
    },
    Joint {
        parent: "B",
        child: "H",
        axis: Axis::Steer,
        through: ["w + c", "0"],
        coordinate: "delta",
        torque: Some("T_delta"),
        stiffness: None,
        damping: None,
    },
    Joint {
        parent: "H",
        child: "F",
        axis: Axis::Y,
        through: ["w", "-r_F"],
        coordinate: "theta_F",
        torque: None,
        stiffness: None,
        damping: None,
    },
];

pub const WHEELS: [Wheel; 2] = [
    Wheel {
        body: "R",
        radius: "r_R",
    },
    Wheel {
        body: "F",
        radius: "r_F",
    },
];

pub const MODEL: Model = Model {
    name: "Whipple bicycle",
    bodies: &BODIES,
    joints: &JOINTS,
    wheels: &WHEELS,
    base: "B",
    lean_torque: "T_phi",
    quantities: &[],
};
