//! The models as data: each model is one file here, its rigid bodies (mass,
//! mass centre and inertia in the symbols of its parameters), the revolute
//! joints that connect them (axis, coordinate, optional spring, damper and
//! torque), its knife-edge wheels and the applied lean torque. The routes
//! read a description; nothing about a model is written into their code
//! paths except what every bicycle shares (see [`Model::chassis`]).
//!
//! * [`whipple`]: the benchmark's four bodies R, B, H, F;
//! * [`rider_lean`]: the same and the rider's upper body G on a hinge of B.

pub mod rider_lean;
pub mod whipple;

use symbolica::atom::Atom;

use crate::model::symbols::{expr, named};

/// A body's inertia tensor about its mass centre, in its own axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inertia {
    /// An axisymmetric wheel: I_xx about every diameter, I_yy about its
    /// axle (the y axis), so I_zz = I_xx and the spin angle never enters.
    Wheel { xx: &'static str, yy: &'static str },
    /// A body symmetric about its x–z plane.
    Frame {
        xx: &'static str,
        yy: &'static str,
        zz: &'static str,
        xz: &'static str,
    },
}

/// One rigid body of a model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Body {
    /// Its letter (`R`): joints and wheels name bodies by it.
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

/// The axis of a revolute joint, fixed in the parent body, in the parent's
/// axes at the reference configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Forward (x): a lean hinge.
    X,
    /// Sideways (y): an axle.
    Y,
    /// Down (z).
    Z,
    /// The steer axis (sin λ, 0, cos λ).
    Steer,
}

/// A revolute joint: `child` turns relative to `parent` about `axis`
/// through the point `through` (x, z) of the reference configuration, by
/// the angle `coordinate`. The parent applies `torque` (if any) to the
/// child about the axis, and a spring `stiffness · coordinate` and a damper
/// `damping · rate` resist it; the reactions act on the parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Joint {
    pub parent: &'static str,
    pub child: &'static str,
    pub axis: Axis,
    pub through: [&'static str; 2],
    /// Its angle's symbol; the rate and acceleration are `{coordinate}_d`
    /// and `{coordinate}_dd`.
    pub coordinate: &'static str,
    pub torque: Option<&'static str>,
    pub stiffness: Option<&'static str>,
    pub damping: Option<&'static str>,
}

/// A knife-edge wheel rolling without slip: the body and its radius.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Wheel {
    pub body: &'static str,
    pub radius: &'static str,
}

/// A parameter of a model beyond Table 1's, described for the generated
/// code and the LaTeX appendix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Quantity {
    /// Its symbol in the description (`m_G`).
    pub symbol: &'static str,
    /// How LaTeX writes it (`m_G`, `I_{Gxx}`).
    pub latex: &'static str,
    /// What it is (`upper body mass`).
    pub meaning: &'static str,
    /// Its SI unit, plain (`kg m^2`, `N m/rad`).
    pub unit: &'static str,
}

/// A model: its bodies, joints and wheels. The rear frame is the base: it
/// yaws, leans (the lean torque acts on it about the lean axis) and pitches
/// as the front wheel's contact requires.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Model {
    /// The model's name in messages and proofs (`Whipple bicycle`).
    pub name: &'static str,
    pub bodies: &'static [Body],
    pub joints: &'static [Joint],
    pub wheels: &'static [Wheel],
    /// The base body (the rear frame).
    pub base: &'static str,
    pub lean_torque: &'static str,
    /// Its parameters beyond Table 1's, each described, in the order the
    /// description meets them.
    pub quantities: &'static [Quantity],
}

/// The letters of the bodies every model of these routes has: the rear
/// wheel, the rear frame, the front frame and the front wheel.
pub const CHASSIS: [&str; 4] = ["R", "B", "H", "F"];

/// The bodies the routes know of in every model, and the joints beyond.
#[derive(Debug, Clone, Copy)]
pub struct Chassis {
    /// R, B, H, F.
    pub bodies: [&'static Body; 4],
    /// The rear and front wheels' radii, from the wheels.
    pub radii: [&'static str; 2],
    /// The steer joint's point.
    pub steer_point: [&'static str; 2],
    /// The joints of the bodies beyond the four, each with its child body
    /// and its parent's index in R, B, H, F.
    pub extra: [Option<Extra>; 4],
}

/// A body beyond the four, on a revolute joint of B or H.
#[derive(Debug, Clone, Copy)]
pub struct Extra {
    pub joint: &'static Joint,
    pub body: &'static Body,
    /// The parent's index in R, B, H, F (1 or 2).
    pub parent: usize,
}

impl Model {
    /// The body with `letter`.
    pub fn body(&self, letter: &str) -> Result<&'static Body, String> {
        self.bodies
            .iter()
            .find(|b| b.letter == letter)
            .ok_or_else(|| format!("the {} has no body `{letter}`", self.name))
    }

    /// The joint that carries `child`.
    pub fn joint_of(&self, child: &str) -> Option<&'static Joint> {
        self.joints.iter().find(|j| j.child == child)
    }

    /// Checks the rules the routes rely on and returns the four bodies
    /// every bicycle has, with the bodies beyond them: R and F are
    /// axisymmetric wheels on axles (y) of B and H through their centres,
    /// with their radii, standing on the ground (centre z = −radius); H is
    /// on B's steer axis; every other body hangs on a revolute joint of B
    /// or H (at most four); every body but the base has exactly one joint.
    pub fn chassis(&'static self) -> Result<Chassis, String> {
        let fail = |rule: String| format!("the {}: {rule}", self.name);
        let [r, b, h, f] = CHASSIS.map(|l| self.body(l));
        let (r, b, h, f) = (r?, b?, h?, f?);
        if self.base != b.letter {
            return Err(fail(format!(
                "the base must be the rear frame {}",
                b.letter
            )));
        }
        for body in self.bodies {
            let joints = self
                .joints
                .iter()
                .filter(|j| j.child == body.letter)
                .count();
            let wanted = usize::from(body.letter != self.base);
            if joints != wanted {
                return Err(fail(format!(
                    "the {} has {joints} joints carrying it, not {wanted}",
                    body.name
                )));
            }
        }
        let mut radii = [""; 2];
        for (k, (wheel, carrier)) in [(r, b), (f, h)].into_iter().enumerate() {
            let joint = self.joint_of(wheel.letter).expect("checked above");
            let is_wheel = matches!(wheel.inertia, Inertia::Wheel { .. });
            if !is_wheel || joint.parent != carrier.letter || joint.axis != Axis::Y {
                return Err(fail(format!(
                    "the {} must be an axisymmetric wheel on an axle (y) of the {}",
                    wheel.name, carrier.name
                )));
            }
            if joint.through != wheel.centre {
                return Err(fail(format!(
                    "the {}'s axle must pass through its centre",
                    wheel.name
                )));
            }
            let w = self
                .wheels
                .iter()
                .find(|w| w.body == wheel.letter)
                .ok_or_else(|| fail(format!("the {} is not a wheel", wheel.name)))?;
            if expr(wheel.centre[1])? != -expr(w.radius)? {
                return Err(fail(format!(
                    "the {}'s centre must be its radius {} above the ground",
                    wheel.name, w.radius
                )));
            }
            radii[k] = w.radius;
        }
        if self.wheels.len() != 2 {
            return Err(fail("the routes roll on two wheels, R and F".into()));
        }
        let steer = self.joint_of(h.letter).expect("checked above");
        if steer.parent != b.letter || steer.axis != Axis::Steer {
            return Err(fail(format!(
                "the {} must turn on the steer axis of the {}",
                h.name, b.name
            )));
        }
        let mut extra = [None; 4];
        let mut count = 0;
        for joint in self.joints {
            if CHASSIS.contains(&joint.child) {
                continue;
            }
            let parent = [b.letter, h.letter]
                .iter()
                .position(|&l| l == joint.parent)
                .ok_or_else(|| {
                    fail(format!(
                        "the joint of `{}` must hang on the rear frame or the front frame",
                        joint.child
                    ))
                })?;
            let slot = extra
                .get_mut(count)
                .ok_or_else(|| fail("at most four bodies beyond R, B, H, F".into()))?;
            *slot = Some(Extra {
                joint,
                body: self.body(joint.child)?,
                parent: parent + 1,
            });
            count += 1;
        }
        Ok(Chassis {
            bodies: [r, b, h, f],
            radii,
            steer_point: steer.through,
            extra,
        })
    }
}

impl Chassis {
    /// The bodies beyond the four, in the order of the model's joints.
    pub fn extra(&self) -> impl Iterator<Item = &Extra> {
        self.extra.iter().flatten()
    }

    /// The frames that carry bodies beyond the four (indices in R, B, H, F),
    /// each once, in order.
    pub fn parents(&self) -> Vec<usize> {
        let mut out: Vec<usize> = self.extra().map(|e| e.parent).collect();
        out.sort_unstable();
        out.dedup();
        out
    }
}

/// A quantity of a model as an expression: Table 1's symbols and
/// expressions in them, or a symbol of the model's own (created on first
/// use).
pub fn quantity(text: &str) -> Result<Atom, String> {
    let plain = text.starts_with(|c: char| c.is_ascii_alphabetic())
        && text.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if plain {
        Ok(Atom::var(named(text)))
    } else {
        expr(text)
    }
}

impl Body {
    pub fn mass(&self) -> Result<Atom, String> {
        quantity(self.mass)
    }

    /// The mass centre in the reference configuration.
    pub fn centre(&self) -> Result<[Atom; 3], String> {
        Ok([
            quantity(self.centre[0])?,
            Atom::num(0),
            quantity(self.centre[1])?,
        ])
    }

    /// The inertia tensor in the body's own axes.
    pub fn inertia(&self) -> Result<[[Atom; 3]; 3], String> {
        let z = || Atom::num(0);
        Ok(match self.inertia {
            Inertia::Wheel { xx, yy } => [
                [quantity(xx)?, z(), z()],
                [z(), quantity(yy)?, z()],
                [z(), z(), quantity(xx)?],
            ],
            Inertia::Frame { xx, yy, zz, xz } => [
                [quantity(xx)?, z(), quantity(xz)?],
                [z(), quantity(yy)?, z()],
                [quantity(xz)?, z(), quantity(zz)?],
            ],
        })
    }

    /// Its parameters' symbols' names: mass, centre (x, z), inertia (xx,
    /// yy, zz, xz; a wheel's xx, yy).
    pub fn parameters(&self) -> Vec<&'static str> {
        let mut out = vec![self.mass, self.centre[0], self.centre[1]];
        match self.inertia {
            Inertia::Wheel { xx, yy } => out.extend([xx, yy]),
            Inertia::Frame { xx, yy, zz, xz } => out.extend([xx, yy, zz, xz]),
        }
        out
    }
}

/// The LaTeX of a coordinate: `phi_r` → `\phi_r`.
pub fn coordinate_latex(name: &str) -> String {
    let (base, rest) = name.split_once('_').unwrap_or((name, ""));
    let greek = ["phi", "delta", "theta", "psi", "alpha", "beta", "gamma"];
    let base = if greek.contains(&base) {
        format!(r"\{base}")
    } else {
        base.to_string()
    };
    match rest {
        "" => base,
        r => format!("{base}_{{{r}}}"),
    }
}
