//! The four rigid bodies of the Whipple bicycle as data: each one's mass,
//! mass centre in the reference configuration and inertia tensor about
//! it, in the symbols of Table 1. The first-principles route
//! ([`crate::bodies`]) and the nonlinear one ([`crate::nonlinear`]) build
//! their bodies from this one table.

use symbolica::atom::Atom;

use crate::model::symbols::expr;

/// A body's inertia tensor about its mass centre, in its own axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inertia {
    /// An axisymmetric wheel: I_xx about every diameter, I_yy about its
    /// axle (the y axis), so I_zz = I_xx and the spin angle never enters.
    Wheel { xx: &'static str, yy: &'static str },
    /// A frame, symmetric about its x–z plane.
    Frame {
        xx: &'static str,
        yy: &'static str,
        zz: &'static str,
        xz: &'static str,
    },
}

/// One rigid body of the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Body {
    /// The paper's letter (`R`).
    pub letter: &'static str,
    /// What it is, for messages (`rear wheel R`).
    pub name: &'static str,
    /// The symbol of its mass.
    pub mass: &'static str,
    /// Its mass centre (x, z) in the reference configuration, relative to
    /// the rear contact P (y is 0: the bicycle is symmetric).
    pub centre: [&'static str; 2],
    pub inertia: Inertia,
}

/// The rear wheel R, rear frame B, front frame H and front wheel F, in
/// this order everywhere.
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

impl Body {
    pub fn mass(&self) -> Result<Atom, String> {
        expr(self.mass)
    }

    /// The mass centre in the reference configuration.
    pub fn centre(&self) -> Result<[Atom; 3], String> {
        Ok([expr(self.centre[0])?, Atom::num(0), expr(self.centre[1])?])
    }

    /// The inertia tensor in the body's own axes.
    pub fn inertia(&self) -> Result<[[Atom; 3]; 3], String> {
        let z = || Atom::num(0);
        Ok(match self.inertia {
            Inertia::Wheel { xx, yy } => [
                [expr(xx)?, z(), z()],
                [z(), expr(yy)?, z()],
                [z(), z(), expr(xx)?],
            ],
            Inertia::Frame { xx, yy, zz, xz } => [
                [expr(xx)?, z(), expr(xz)?],
                [z(), expr(yy)?, z()],
                [expr(xz)?, z(), expr(zz)?],
            ],
        })
    }
}
