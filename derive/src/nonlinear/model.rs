//! The Whipple bicycle without small-angle truncation: configuration,
//! constraints and Kane's equations as one straight-line program.
//!
//! Axes (the paper's): x forward, y right, z down; everything is written in
//! the yaw frame A (the inertial axes turned by ψ about z), with the rear
//! contact point P as origin. The rear frame B is leaned by φ about A's x
//! axis and pitched by θ_B about its own y axis, R_B = R_x(φ) R_y(θ_B); the
//! front frame H turns by δ about the steer axis λ̂ = (sin λ, 0, cos λ) of B,
//! R_H = R_B R_λ̂(δ); the wheels spin by θ_R, θ_F relative to their frames.
//! The reference configuration (all angles zero) is Table 1's.
//!
//! Speeds: the six rates ψ̇, φ̇, θ̇_B, δ̇, θ̇_R, θ̇_F. Every velocity is built
//! from its partial velocities with respect to them by the rigid-body
//! rule v_Y = v_X + ω × (Y − X), starting from the rear wheel, whose
//! material contact point does not move (rear no-slip, both directions).
//! The front wheel's material contact point must not move either: its
//! vertical component is the time derivative of the holonomic constraint
//! z_Q = 0, which gives θ̇_B; the horizontal ones give ψ̇ and θ̇_F. With
//! those, every velocity is linear in the independent speeds
//! u = (φ̇, δ̇, θ̇_R), and Kane's equations, M u̇ = F, follow:
//!
//! M_rs = Σ m V_r·V_s + W_r·I W_s,
//! F_r = Σ m g ẑ·V_r + T_r − Σ [m a⁰·V_r + (I α⁰ + ω × I ω)·W_r],
//!
//! where V_r, W_r are the partial velocities of a body's centre of mass
//! and its angular velocity with respect to u_r, a⁰ and α⁰ the
//! accelerations with u̇ = 0 (the time derivative of the A-frame
//! components by the chain rule, plus ψ̇ ẑ × for the turning of A), and the
//! torques' generalized forces T_r = (T_φ, T_δ, T_θR): the lean torque acts
//! on B about A's x axis, whose partial angular velocity of B is 1 for φ̇
//! and 0 otherwise; the steer and hub torques act between two bodies whose
//! relative angular velocities are δ̇ λ̂ and θ̇_R ŷ_B, unit axes.

use symbolica::atom::{Atom, AtomCore, Symbol};

use super::builder::Builder;
use crate::model::symbols::{self, expr};
use crate::models::Inertia;
use crate::models::whipple::BODIES;
use crate::tools::vector::{self as vec, Matrix, Vector};

/// What the program computes, as expressions over its quantities.
#[derive(Debug, Clone)]
pub struct Model {
    /// The front contact point's height below the ground, z_Q (0 on the
    /// ground).
    pub residual: Atom,
    /// ∂z_Q / ∂(φ, θ_B, δ).
    pub residual_gradient: [Atom; 3],
    /// The front contact point Q and the front wheel's heading (unit,
    /// horizontal), x and y in A's axes: where the heading is
    /// perpendicular to P→Q the constraints do not determine the yaw rate.
    pub front_point: [Atom; 2],
    pub front_heading: [Atom; 2],
    /// |â × ẑ| of the front axle â: the cosine of the front wheel's tilt
    /// from the vertical (0 where it lies on the ground).
    pub front_upright: Atom,
    /// ẋ_P, ẏ_P, ψ̇, θ̇_B, θ̇_F.
    pub rates: [Atom; 5],
    /// The mass matrix of u̇ = (φ̈, δ̈, θ̈_R, then a rider's φ̈_r),
    /// symmetric.
    pub mass: Vec<Vec<Atom>>,
    pub forcing: Vec<Atom>,
    /// Kinetic plus gravitational potential energy, heights from the
    /// ground.
    pub energy: Atom,
    /// The velocity of the front wheel's material contact point, which the
    /// constraints make zero (kept for the tests).
    pub front_contact_velocity: Vector,
    /// The velocity of the rear contact point P, in A's axes.
    pub rear_contact_velocity: Vector,
}

/// The rates in the order of the partial velocities: the six of the
/// Whipple bicycle, then each jointed body's joint angle
/// ([`Inputs::rate_names`]).
const RATES: [&str; 6] = ["psi", "phi", "theta_b", "delta", "theta_r", "theta_f"];
const RATES_LATEX: [&str; 6] = [
    r"\psi",
    r"\phi",
    r"\theta_B",
    r"\delta",
    r"\theta_R",
    r"\theta_F",
];
/// Indices into [`RATES`].
const PSI: usize = 0;
const PHI: usize = 1;
const THETA_B: usize = 2;
const DELTA: usize = 3;
const THETA_R: usize = 4;
const THETA_F: usize = 5;

/// One vector per rate.
type Partials = Vec<Vector>;

fn zeros(rates: usize) -> Partials {
    (0..rates).map(|_| vec::zero()).collect()
}

fn v(x: Atom, y: Atom, z: Atom) -> Vector {
    [x, y, z]
}

fn rot_x(s: &Atom, c: &Atom) -> Matrix {
    let (o, l) = (|| Atom::num(0), || Atom::num(1));
    [
        [l(), o(), o()],
        [o(), c.clone(), -s],
        [o(), s.clone(), c.clone()],
    ]
}

fn rot_y(s: &Atom, c: &Atom) -> Matrix {
    let (o, l) = (|| Atom::num(0), || Atom::num(1));
    [
        [c.clone(), o(), s.clone()],
        [o(), l(), o()],
        [-s, o(), c.clone()],
    ]
}

/// The rotation by the angle (sin, cos) about the unit vector `k`:
/// cos I + sin [k]× + (1 − cos) k kᵀ.
fn rot_axis(k: &Vector, s: &Atom, c: &Atom) -> Matrix {
    let skew = vec::skew(k);
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let id = Atom::num(i64::from(i == j));
            c * id + s * &skew[i][j] + (Atom::num(1) - c) * &k[i] * &k[j]
        })
    })
}

/// The symbols the program reads besides the parameters.
pub struct Inputs {
    pub sin_phi: Symbol,
    pub cos_phi: Symbol,
    pub sin_theta_b: Symbol,
    pub cos_theta_b: Symbol,
    pub sin_delta: Symbol,
    pub cos_delta: Symbol,
    pub sin_psi: Symbol,
    pub cos_psi: Symbol,
    pub sin_lambda: Symbol,
    pub cos_lambda: Symbol,
    /// φ̇, δ̇, θ̇_R, then each jointed body's joint rate.
    pub speeds: Vec<Symbol>,
    /// T_φ, T_δ, T_θR, then the joints' torques (of those that have one).
    pub torques: Vec<Symbol>,
    /// The bodies beyond the four, each on a revolute joint of B or H, in
    /// the order of the model's joints.
    pub jointed: Vec<Jointed>,
    /// The model's description, for one with bodies beyond the four.
    pub model: Option<&'static crate::models::Model>,
}

/// A body beyond the four on a revolute joint of the rear frame B or the
/// front frame H (the leaning rider's upper body G): the inputs it adds
/// and its description.
pub struct Jointed {
    /// The joint's angle q, sin q, cos q, and its rate.
    pub angle: Symbol,
    pub sin: Symbol,
    pub cos: Symbol,
    pub speed: Symbol,
    /// The joint's torque, if it has one.
    pub torque: Option<Symbol>,
    pub body: &'static crate::models::Body,
    pub joint: &'static crate::models::Joint,
    /// The parent's index in R, B, H, F (1 or 2).
    pub parent: usize,
}

impl Jointed {
    /// The joint's point's name in the program (`j` for (x_J, z_J)).
    fn point_name(&self) -> String {
        let x = self.joint.through[0];
        match x.strip_prefix("x_") {
            Some(rest) if !rest.is_empty() => rest.to_lowercase(),
            _ => format!("j{}", self.body.letter.to_lowercase()),
        }
    }
}

impl Inputs {
    /// The rates the partial velocities are taken with respect to.
    fn rates(&self) -> usize {
        6 + self.jointed.len()
    }

    /// Each rate's name in the program and in LaTeX.
    fn rate_names(&self) -> Vec<(String, String)> {
        let mut out: Vec<(String, String)> = RATES
            .iter()
            .zip(RATES_LATEX)
            .map(|(n, l)| (n.to_string(), l.to_string()))
            .collect();
        for j in &self.jointed {
            let c = j.joint.coordinate;
            out.push((c.to_string(), crate::models::coordinate_latex(c)));
        }
        out
    }

    /// The independent speeds among the rates.
    fn independent(&self) -> Vec<usize> {
        let mut out = vec![PHI, DELTA, THETA_R];
        out.extend((0..self.jointed.len()).map(|e| 6 + e));
        out
    }

    /// The inputs of `model`: the Whipple bicycle's, and each body beyond
    /// the four with its joint's angle (its sine, cosine and rate) and
    /// torque, from the description.
    pub fn with_model(model: &'static crate::models::Model) -> Result<Inputs, String> {
        let mut inputs = Inputs::new();
        inputs.model = Some(model);
        let chassis = model.chassis()?;
        let named = crate::model::symbols::named;
        for extra in chassis.extra() {
            let c = extra.joint.coordinate;
            let speed = named(&format!("{c}_d"));
            let torque = extra.joint.torque.map(named);
            inputs.speeds.push(speed);
            inputs.torques.extend(torque);
            inputs.jointed.push(Jointed {
                angle: named(c),
                sin: named(&format!("sin_{c}")),
                cos: named(&format!("cos_{c}")),
                speed,
                torque,
                body: extra.body,
                joint: extra.joint,
                parent: extra.parent,
            });
        }
        Ok(inputs)
    }

    /// The leaning rider's inputs ([`crate::models::rider_lean`]).
    pub fn with_rider() -> Result<Inputs, String> {
        Inputs::with_model(&crate::models::rider_lean::MODEL)
    }
}

impl Inputs {
    pub fn new() -> Inputs {
        let m = symbols::symbols();
        let n = &m.nonlinear;
        let b = &m.bodies;
        Inputs {
            sin_phi: n.sin_phi,
            cos_phi: n.cos_phi,
            sin_theta_b: n.sin_theta_b,
            cos_theta_b: n.cos_theta_b,
            sin_delta: n.sin_delta,
            cos_delta: n.cos_delta,
            sin_psi: n.sin_psi,
            cos_psi: n.cos_psi,
            sin_lambda: b.sin_lambda,
            cos_lambda: b.cos_lambda,
            speeds: vec![m.phi[1], m.delta[1], m.theta_r[0]],
            torques: vec![m.t_phi, m.t_delta, b.t_theta_r],
            jointed: Vec::new(),
            model: None,
        }
    }

    /// Each input symbol with its name in the generated code and in LaTeX.
    pub fn names(&self) -> Vec<(Symbol, String, String)> {
        let base = [
            (self.sin_phi, "sin_phi", r"\sin\phi"),
            (self.cos_phi, "cos_phi", r"\cos\phi"),
            (self.sin_theta_b, "sin_theta_b", r"\sin\theta_B"),
            (self.cos_theta_b, "cos_theta_b", r"\cos\theta_B"),
            (self.sin_delta, "sin_delta", r"\sin\delta"),
            (self.cos_delta, "cos_delta", r"\cos\delta"),
            (self.sin_psi, "sin_psi", r"\sin\psi"),
            (self.cos_psi, "cos_psi", r"\cos\psi"),
            (self.sin_lambda, "sin_lambda", r"\sin\lambda"),
            (self.cos_lambda, "cos_lambda", r"\cos\lambda"),
            (self.speeds[0], "phi_d", r"\dot\phi"),
            (self.speeds[1], "delta_d", r"\dot\delta"),
            (self.speeds[2], "theta_r_d", r"\dot\theta_R"),
            (self.torques[0], "t_phi", r"T_\phi"),
            (self.torques[1], "t_delta", r"T_\delta"),
            (self.torques[2], "t_theta_r", r"T_{\theta_R}"),
        ];
        let mut out: Vec<(Symbol, String, String)> = base
            .into_iter()
            .map(|(s, n, l)| (s, n.to_string(), l.to_string()))
            .collect();
        for j in &self.jointed {
            let c = j.joint.coordinate;
            let l = crate::models::coordinate_latex(c);
            out.push((j.angle, c.to_string(), l.clone()));
            out.push((j.sin, format!("sin_{c}"), format!(r"\sin{l}")));
            out.push((j.cos, format!("cos_{c}"), format!(r"\cos{l}")));
            out.push((j.speed, format!("{c}_d"), format!(r"\dot{{{l}}}")));
            if let Some(t) = j.torque {
                let name = t.get_stripped_name();
                out.push((t, name.to_lowercase(), name.to_string()));
            }
        }
        out
    }

    /// The seeds of ∂/∂φ, ∂/∂θ_B, ∂/∂δ.
    fn angle_seeds(&self) -> [Vec<(Symbol, Atom)>; 3] {
        let pair = |s: Symbol, c: Symbol| vec![(s, Atom::var(c)), (c, -Atom::var(s))];
        [
            pair(self.sin_phi, self.cos_phi),
            pair(self.sin_theta_b, self.cos_theta_b),
            pair(self.sin_delta, self.cos_delta),
        ]
    }
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs::new()
    }
}

/// One rigid body: mass, inertia about its centre in A's axes, and its
/// centre's position in A.
struct Body {
    name: &'static str,
    latex: &'static str,
    mass: Atom,
    inertia: Matrix,
    centre: Vector,
}

impl Body {
    /// I x in A's axes; `x_latex` names x.
    fn inertia_times(&self, b: &mut Builder, name: &str, x_latex: &str, x: &Vector) -> Vector {
        b.vector(
            name,
            &format!(r"\left(I^{} {x_latex}\right)_{{#}}", self.latex),
            vec::apply(&self.inertia, x),
        )
    }
}

/// A symmetric matrix of quantities `name_ij`, i ≤ j, mirrored.
fn symmetric(b: &mut Builder, name: &str, latex: &str, m: &Matrix) -> Matrix {
    let mut out: Matrix = Default::default();
    for i in 0..3 {
        for j in i..3 {
            let e = b.named(
                &format!("{name}_{}{}", i + 1, j + 1),
                &format!("{latex}_{{{}{}}}", i + 1, j + 1),
                m[i][j].clone(),
            );
            out[i][j] = e.clone();
            out[j][i] = e;
        }
    }
    out
}

/// A frame's inertia tensor in A's axes, R I Rᵀ, from its own (`xx`, `yy`,
/// `zz`, `xz`; symmetric about its x–z plane) and its orientation R.
fn frame_in_a(b: &mut Builder, name: &str, latex: &str, own: &Matrix, r: &Matrix) -> Matrix {
    let turned = vec::mul(&vec::mul(r, own), &vec::transpose(r));
    symmetric(b, name, latex, &turned)
}

/// An axisymmetric wheel's inertia tensor in A's axes: I_xx about every
/// axis normal to its axle `a`, I_yy about the axle,
/// I_xx 1 + (I_yy − I_xx) a aᵀ; the spin angle does not enter.
fn wheel_in_a(
    b: &mut Builder,
    name: &str,
    latex: &str,
    xx: &Atom,
    yy: &Atom,
    a: &Vector,
) -> Matrix {
    let m: Matrix = std::array::from_fn(|i| {
        std::array::from_fn(|j| xx * Atom::num(i64::from(i == j)) + (yy - xx) * &a[i] * &a[j])
    });
    symmetric(b, name, latex, &m)
}

/// The orientations of the frames and the axes the bodies turn about, in
/// A's axes.
struct Orientations {
    rear: Matrix,
    front: Matrix,
    steer_axis: Vector,
    rear_axle: Vector,
    front_axle: Vector,
    /// Each jointed body's orientation (its parent's turned about the
    /// joint's axis by the joint's angle) and the joint's axis.
    jointed: Vec<(Matrix, Vector)>,
}

/// The points the bodies are placed by, relative to P.
struct Positions {
    rear_centre: Vector,
    steer_point: Vector,
    frame_centre: Vector,
    fork_centre: Vector,
    front_centre: Vector,
    /// Each jointed body's joint point and mass centre.
    jointed: Vec<(Vector, Vector)>,
}

/// The front contact point and the holonomic constraint z_Q = 0.
struct Contact {
    /// |â × ẑ| of the front axle.
    upright: Atom,
    /// From the front wheel's centre to its lowest point.
    to_contact: Vector,
    point: Vector,
    heading: [Atom; 2],
    /// ∂z_Q / ∂(φ, θ_B, δ).
    gradient: [Atom; 3],
}

/// The dependent rates θ̇_B, ψ̇, θ̇_F: each one's coefficient per
/// independent speed, and the rate itself.
struct Dependent {
    /// The independent speeds' indices among the rates, and every rate's
    /// names.
    independent: Vec<usize>,
    names: Vec<(String, String)>,
    pitch: Vec<Atom>,
    yaw: Vec<Atom>,
    spin: Vec<Atom>,
    pitch_rate: Atom,
    yaw_rate: Atom,
    spin_rate: Atom,
}

/// Each body's partial velocities and angular velocities with respect to
/// the independent speeds, and its velocity and angular velocity.
struct Motion {
    v_ind: Vec<Vec<Vector>>,
    w_ind: Vec<Vec<Vector>>,
    velocity: Vec<Vector>,
    omega: Vec<Vector>,
}

/// The orientations: R_B = R_x(φ) R_y(θ_B), R_H = R_B R_λ̂(δ).
fn orientations(b: &mut Builder, inputs: &Inputs) -> Orientations {
    let var = Atom::var;
    let (sp, cp) = (var(inputs.sin_phi), var(inputs.cos_phi));
    let (st, ct) = (var(inputs.sin_theta_b), var(inputs.cos_theta_b));
    let (sd, cd) = (var(inputs.sin_delta), var(inputs.cos_delta));
    let (sl, cl) = (var(inputs.sin_lambda), var(inputs.cos_lambda));
    let lean = rot_x(&sp, &cp);
    let rear = b.matrix("rb", "R^B", vec::mul(&lean, &rot_y(&st, &ct)));
    let axis_b: Vector = [sl, Atom::num(0), cl];
    let steer = b.matrix("rs", r"R^{\lambda}", rot_axis(&axis_b, &sd, &cd));
    let front = b.matrix("rh", "R^H", vec::mul(&rear, &steer));
    let steer_axis = b.vector("lam", r"\hat\lambda", vec::apply(&rear, &axis_b));
    let rear_axle = v(Atom::num(0), cp, sp);
    let front_axle = vec::column(&front, 1);
    let jointed = inputs
        .jointed
        .iter()
        .map(|j| {
            let (s, c) = (var(j.sin), var(j.cos));
            let parent = if j.parent == 1 { &rear } else { &front };
            use crate::models::Axis;
            let (turn, axis) = match j.joint.axis {
                Axis::X => (rot_x(&s, &c), vec::column(parent, 0)),
                Axis::Y => (rot_y(&s, &c), vec::column(parent, 1)),
                Axis::Z => (rot_axis(&vec::unit(2), &s, &c), vec::column(parent, 2)),
                Axis::Steer => (rot_axis(&axis_b, &s, &c), vec::apply(parent, &axis_b)),
            };
            let letter = j.body.letter;
            let turned = b.matrix(
                &format!("r{}", letter.to_lowercase()),
                &format!("R^{letter}"),
                vec::mul(parent, &turn),
            );
            (turned, axis)
        })
        .collect();
    Orientations {
        rear,
        front,
        steer_axis,
        rear_axle,
        front_axle,
        jointed,
    }
}

/// The mass centres and the steer axis's point on the ground, placed by
/// the orientations: points of B turn about the rear wheel's centre,
/// points of H about the steer axis's point (w + c, 0, 0) of the
/// reference configuration.
fn positions(b: &mut Builder, inputs: &Inputs, o: &Orientations) -> Result<Positions, String> {
    let (sp, cp) = (Atom::var(inputs.sin_phi), Atom::var(inputs.cos_phi));
    let (w, c, r_r) = (expr("w")?, expr("c")?, expr("r_R")?);
    let rear_centre = v(Atom::num(0), &r_r * &sp, -(&r_r * &cp));
    let rear_centre_ref = v(Atom::num(0), Atom::num(0), -&r_r);
    let in_rear = |b: &mut Builder, name: &str, latex: &str, p0: &Vector| {
        let turned = vec::apply(&o.rear, &vec::sub(p0, &rear_centre_ref));
        b.vector(name, latex, vec::add(&rear_centre, &turned))
    };
    let steer_ref = v(&w + &c, Atom::num(0), Atom::num(0));
    let steer_point = in_rear(b, "s", "S", &steer_ref);
    let frame_centre = in_rear(b, "b", "B", &BODIES[1].centre()?);
    let in_front = |b: &mut Builder, name: &str, latex: &str, p0: &Vector| {
        let turned = vec::apply(&o.front, &vec::sub(p0, &steer_ref));
        b.vector(name, latex, vec::add(&steer_point, &turned))
    };
    let fork_centre = in_front(b, "h", "H", &BODIES[2].centre()?);
    let front_centre = in_front(b, "f", "F", &BODIES[3].centre()?);
    let mut jointed = Vec::new();
    for (j, (turned_frame, _)) in inputs.jointed.iter().zip(&o.jointed) {
        let q = crate::models::quantity;
        let hinge_ref = v(q(j.joint.through[0])?, Atom::num(0), q(j.joint.through[1])?);
        let point = j.point_name();
        let latex = point.to_uppercase();
        let hinge = if j.parent == 1 {
            in_rear(b, &point, &latex, &hinge_ref)
        } else {
            in_front(b, &point, &latex, &hinge_ref)
        };
        let turned = vec::apply(turned_frame, &vec::sub(&j.body.centre()?, &hinge_ref));
        let letter = j.body.letter;
        let centre = b.vector(&letter.to_lowercase(), letter, vec::add(&hinge, &turned));
        jointed.push((hinge, centre));
    }
    Ok(Positions {
        rear_centre,
        steer_point,
        frame_centre,
        fork_centre,
        front_centre,
        jointed,
    })
}

/// The front wheel's lowest point: the unit vector in its plane closest to
/// straight down, ĝ = (ẑ − a_z â) / n with n = |â × ẑ| = √(a_x² + a_y²)
/// (its z component (1 − a_z²) / n is n itself, â being a unit vector),
/// and the holonomic constraint's slopes ∂z_Q / ∂(φ, θ_B, δ).
fn front_contact(
    b: &mut Builder,
    inputs: &Inputs,
    o: &Orientations,
    front_centre: &Vector,
) -> Result<Contact, String> {
    let r_f = expr("r_F")?;
    let [ax, ay, az] = o.front_axle.clone();
    let n = b.root("n_f", "n_F", ax.pow(Atom::num(2)) + ay.pow(Atom::num(2)));
    let inv_n = n.pow(Atom::num(-1));
    let down = b.vector(
        "down_f",
        r"\hat g",
        v(-(&az * &ax * &inv_n), -(&az * &ay * &inv_n), n.clone()),
    );
    let to_contact = vec::scale(&r_f, &down);
    let point = b.vector("q", "Q", vec::add(front_centre, &to_contact));
    let heading = [
        b.named("heading_x", r"h_{x}", &ay * &inv_n),
        b.named("heading_y", r"h_{y}", -(&ax * &inv_n)),
    ];
    let seeds = inputs.angle_seeds();
    let mut gradient = Vec::new();
    for (seed, (tag, latex)) in seeds.iter().zip([
        ("dphi", r"\partial_\phi"),
        ("dtheta", r"\partial_{\theta_B}"),
        ("ddelta", r"\partial_\delta"),
    ]) {
        let d = b.derivative(tag, latex, seed, std::slice::from_ref(&point[2]));
        gradient.push(b.named(&format!("g_{tag}"), &format!("{latex} z_Q"), d[0].clone()));
    }
    Ok(Contact {
        upright: n,
        to_contact,
        point,
        heading,
        gradient: [
            gradient[0].clone(),
            gradient[1].clone(),
            gradient[2].clone(),
        ],
    })
}

/// The partial angular velocities of R, B, H, F and the jointed bodies
/// with respect to the rates.
fn angular_partials(o: &Orientations, jointed: &[Jointed], rates: usize) -> Vec<Partials> {
    let mut w_b = zeros(rates);
    w_b[PSI] = vec::unit(2);
    w_b[PHI] = vec::unit(0);
    w_b[THETA_B] = o.rear_axle.clone();
    let mut w_r = w_b.clone();
    w_r[THETA_R] = o.rear_axle.clone();
    let mut w_h = w_b.clone();
    w_h[DELTA] = o.steer_axis.clone();
    let mut w_f = w_h.clone();
    w_f[THETA_F] = o.front_axle.clone();
    let mut out = vec![w_r, w_b, w_h, w_f];
    for (e, ((_, axis), j)) in o.jointed.iter().zip(jointed).enumerate() {
        let mut w = out[j.parent].clone();
        w[6 + e] = axis.clone();
        out.push(w);
    }
    out
}

/// The partial velocities of the point `lever` away from the one whose
/// partial velocities are `from`, on a body with partial angular
/// velocities `omega`: v_Y = v_X + ω × (Y − X).
fn partials(
    b: &mut Builder,
    rates: &[(String, String)],
    name: &str,
    from: &Partials,
    omega: &Partials,
    lever: &Vector,
) -> Partials {
    let mut out = zeros(from.len());
    for k in 0..from.len() {
        let moved = vec::add(&from[k], &vec::cross(&omega[k], lever));
        out[k] = b.vector(
            &format!("v{name}_{}", rates[k].0),
            &format!(r"v^{{{name}}}_{{{} #}}", rates[k].1),
            moved,
        );
    }
    out
}

/// The constraints solved for the dependent rates per independent one:
/// θ̇_B from the holonomic constraint, ψ̇ and θ̇_F from the horizontal
/// components of the front contact's velocity `v_q` (Cramer's rule).
fn dependent_rates(
    b: &mut Builder,
    inputs: &Inputs,
    slopes: &[Atom; 3],
    v_q: &Partials,
) -> Dependent {
    let inv_slope = slopes[1].pow(Atom::num(-1));
    let independent = inputs.independent();
    let names = inputs.rate_names();
    let mut pitch = Vec::new();
    for &k in &independent {
        let slope = match k {
            PHI => -(&slopes[0] * &inv_slope),
            DELTA => -(&slopes[2] * &inv_slope),
            _ => Atom::num(0),
        };
        pitch.push(b.named(
            &format!("pitch_{}", names[k].0),
            &format!(r"\Theta_{{{}}}", names[k].1),
            slope,
        ));
    }
    let det = b.named(
        "det",
        r"\Delta",
        &v_q[PSI][0] * &v_q[THETA_F][1] - &v_q[PSI][1] * &v_q[THETA_F][0],
    );
    let inv_det = det.pow(Atom::num(-1));
    let (mut yaw, mut spin) = (Vec::new(), Vec::new());
    for (r, &k) in independent.iter().enumerate() {
        let known = vec::add(&v_q[k], &vec::scale(&pitch[r], &v_q[THETA_B]));
        let known = b.vector(
            &format!("vq_known_{}", names[k].0),
            &format!(r"\bar v^Q_{{{} #}}", names[k].1),
            known,
        );
        let (a, f) = (&v_q[PSI], &v_q[THETA_F]);
        yaw.push(b.named(
            &format!("yaw_{}", names[k].0),
            &format!(r"\Psi_{{{}}}", names[k].1),
            (-(&known[0] * &f[1]) + &known[1] * &f[0]) * &inv_det,
        ));
        spin.push(b.named(
            &format!("spin_{}", names[k].0),
            &format!(r"\Phi_{{{}}}", names[k].1),
            (-(&a[0] * &known[1]) + &a[1] * &known[0]) * &inv_det,
        ));
    }
    let u: Vec<Atom> = inputs.speeds.iter().map(|&x| Atom::var(x)).collect();
    let mut rate = |name: &str, latex: &str, coefficients: &[Atom]| {
        let sum = coefficients
            .iter()
            .zip(&u)
            .fold(Atom::num(0), |acc, (k, x)| acc + k * x);
        b.named(name, latex, sum)
    };
    let pitch_rate = rate("theta_b_d", r"\dot\theta_B", &pitch);
    let yaw_rate = rate("psi_d", r"\dot\psi", &yaw);
    let spin_rate = rate("theta_f_d", r"\dot\theta_F", &spin);
    Dependent {
        independent,
        names,
        pitch,
        yaw,
        spin,
        pitch_rate,
        yaw_rate,
        spin_rate,
    }
}

impl Dependent {
    /// The partial velocities with respect to the independent speeds, from
    /// those with respect to all six rates.
    fn independent(&self, b: &mut Builder, name: &str, latex: &str, all: &Partials) -> Vec<Vector> {
        (0..self.independent.len())
            .map(|r| {
                let k = self.independent[r];
                let mut x = all[k].clone();
                for (dep, coefficients) in [
                    (PSI, &self.yaw),
                    (THETA_B, &self.pitch),
                    (THETA_F, &self.spin),
                ] {
                    x = vec::add(&x, &vec::scale(&coefficients[r], &all[dep]));
                }
                b.vector(
                    &format!("{name}_{}", self.names[k].0),
                    &format!(r"{latex}_{{{} #}}", self.names[k].1),
                    x,
                )
            })
            .collect()
    }
}

/// Σ_r u_r `partial[r]`, named.
fn total(b: &mut Builder, inputs: &Inputs, name: &str, latex: &str, partial: &[Vector]) -> Vector {
    let sum = (0..partial.len()).fold(vec::zero(), |acc, r| {
        vec::add(&acc, &vec::scale(&Atom::var(inputs.speeds[r]), &partial[r]))
    });
    b.vector(name, latex, sum)
}

/// The bodies of the one table, their inertia turned into A's axes by
/// their orientation (a wheel's by its axle alone).
fn bodies(
    b: &mut Builder,
    inputs: &Inputs,
    o: &Orientations,
    p: &Positions,
) -> Result<Vec<Body>, String> {
    let orientations = [&o.rear, &o.rear, &o.front, &o.front];
    let axles = [&o.rear_axle, &o.rear_axle, &o.front_axle, &o.front_axle];
    let centres = [
        &p.rear_centre,
        &p.frame_centre,
        &p.fork_centre,
        &p.front_centre,
    ];
    let mut bodies = Vec::with_capacity(5);
    for (k, body) in BODIES.iter().enumerate() {
        let (name, latex) = (
            format!("i_{}", body.letter.to_lowercase()),
            format!("I^{}", body.letter),
        );
        let inertia = match body.inertia {
            Inertia::Wheel { xx, yy } => {
                wheel_in_a(b, &name, &latex, &expr(xx)?, &expr(yy)?, axles[k])
            }
            Inertia::Frame { .. } => {
                frame_in_a(b, &name, &latex, &body.inertia()?, orientations[k])
            }
        };
        bodies.push(Body {
            name: body.letter,
            latex: body.letter,
            mass: body.mass()?,
            inertia,
            centre: centres[k].clone(),
        });
    }
    for ((j, (frame, _)), (_, centre)) in inputs.jointed.iter().zip(&o.jointed).zip(&p.jointed) {
        let body = j.body;
        let (name, latex) = (
            format!("i_{}", body.letter.to_lowercase()),
            format!("I^{}", body.letter),
        );
        bodies.push(Body {
            name: body.letter,
            latex: body.letter,
            mass: body.mass()?,
            inertia: frame_in_a(b, &name, &latex, &body.inertia()?, frame),
            centre: centre.clone(),
        });
    }
    Ok(bodies)
}

/// Each body's motion from its partial velocities `linear` and angular
/// velocities `angular` with respect to the six rates.
fn motion(
    b: &mut Builder,
    inputs: &Inputs,
    bodies: &[Body],
    dependent: &Dependent,
    linear: &[&Partials],
    angular: &[Partials],
) -> Motion {
    let mut m = Motion {
        v_ind: Vec::new(),
        w_ind: Vec::new(),
        velocity: Vec::new(),
        omega: Vec::new(),
    };
    for (i, body) in bodies.iter().enumerate() {
        let vn = format!("vi{}", body.name);
        let wn = format!("wi{}", body.name);
        let vi = dependent.independent(b, &vn, &format!("V^{}", body.latex), linear[i]);
        let wi = dependent.independent(b, &wn, &format!("W^{}", body.latex), &angular[i]);
        let velocity = total(
            b,
            inputs,
            &format!("vel{}", body.name),
            &format!("v^{}", body.latex),
            &vi,
        );
        let omega = total(
            b,
            inputs,
            &format!("omega{}", body.name),
            &format!(r"\omega^{}", body.latex),
            &wi,
        );
        m.velocity.push(velocity);
        m.omega.push(omega);
        m.v_ind.push(vi);
        m.w_ind.push(wi);
    }
    m
}

/// The rear contact point's velocity in A's axes (it moves with the wheel
/// centre minus the turning of the lever P → centre: v_P = v_R + r_R
/// (ω_L × ẑ_L), ω_L = ψ̇ ẑ + φ̇ x̂), and ẋ_P, ẏ_P in the inertial axes.
fn rear_contact(
    b: &mut Builder,
    inputs: &Inputs,
    rear_velocity: &Vector,
    yaw_rate: &Atom,
) -> Result<(Vector, Atom, Atom), String> {
    let var = Atom::var;
    let (sp, cp) = (var(inputs.sin_phi), var(inputs.cos_phi));
    let r_r = expr("r_R")?;
    let lean_rate_vector = v(var(inputs.speeds[0]), Atom::num(0), yaw_rate.clone());
    let down_lean = v(Atom::num(0), -sp, cp);
    let v_p = b.vector(
        "vp",
        "v^P",
        vec::add(
            rear_velocity,
            &vec::scale(&r_r, &vec::cross(&lean_rate_vector, &down_lean)),
        ),
    );
    let (sy, cy) = (var(inputs.sin_psi), var(inputs.cos_psi));
    let x_p_d = b.named("x_p_d", r"\dot x_P", &cy * &v_p[0] - &sy * &v_p[1]);
    let y_p_d = b.named("y_p_d", r"\dot y_P", &sy * &v_p[0] + &cy * &v_p[1]);
    Ok((v_p, x_p_d, y_p_d))
}

/// Kane's equations and the energy: accelerations with u̇ = 0 (the chain
/// rule in time on the A-frame components, plus ψ̇ ẑ × for the turning of
/// A), M_rs = Σ m V_r·V_s + W_r·I W_s and
/// F_r = Σ [m g V_r,z − m a⁰·V_r − (I α⁰ + ω × I ω)·W_r] + T_r.
fn kinetics(
    b: &mut Builder,
    inputs: &Inputs,
    bodies: &[Body],
    m: &Motion,
    dependent: &Dependent,
) -> Result<Kinetics, String> {
    let var = Atom::var;
    let (sp, cp) = (var(inputs.sin_phi), var(inputs.cos_phi));
    let (st, ct) = (var(inputs.sin_theta_b), var(inputs.cos_theta_b));
    let (sd, cd) = (var(inputs.sin_delta), var(inputs.cos_delta));
    let u: Vec<Atom> = inputs.speeds.iter().map(|&x| var(x)).collect();
    let n = u.len();
    let g = expr("g")?;
    let mut time_seeds: Vec<(Symbol, Atom)> = vec![
        (inputs.sin_phi, &cp * &u[0]),
        (inputs.cos_phi, -(&sp * &u[0])),
        (inputs.sin_theta_b, &ct * &dependent.pitch_rate),
        (inputs.cos_theta_b, -(&st * &dependent.pitch_rate)),
        (inputs.sin_delta, &cd * &u[1]),
        (inputs.cos_delta, -(&sd * &u[1])),
    ];
    for (e, j) in inputs.jointed.iter().enumerate() {
        let (sj, cj) = (var(j.sin), var(j.cos));
        time_seeds.push((j.sin, &cj * &u[3 + e]));
        time_seeds.push((j.cos, -(&sj * &u[3 + e])));
    }
    let yaw_vector = v(Atom::num(0), Atom::num(0), dependent.yaw_rate.clone());
    let mut flat: Vec<Atom> = Vec::new();
    for i in 0..bodies.len() {
        flat.extend(m.velocity[i].iter().cloned());
        flat.extend(m.omega[i].iter().cloned());
    }
    let rates_of = b.derivative("dt", r"\frac{d}{dt}", &time_seeds, &flat);
    let mut forcing: Vec<Atom> = vec![Atom::num(0); n];
    let mut mass: Vec<Vec<Atom>> = vec![vec![Atom::num(0); n]; n];
    let mut energy = Atom::num(0);
    for (i, body) in bodies.iter().enumerate() {
        let at = |k: usize| rates_of[6 * i + k].clone();
        let accel = b.vector(
            &format!("acc{}", body.name),
            &format!("a^{}", body.latex),
            vec::add(
                &v(at(0), at(1), at(2)),
                &vec::cross(&yaw_vector, &m.velocity[i]),
            ),
        );
        let alpha = b.vector(
            &format!("alpha{}", body.name),
            &format!(r"\alpha^{}", body.latex),
            vec::add(
                &v(at(3), at(4), at(5)),
                &vec::cross(&yaw_vector, &m.omega[i]),
            ),
        );
        let name = |what: &str| format!("{what}{}", body.name);
        let i_omega = body.inertia_times(
            b,
            &name("iw"),
            &format!(r"\omega^{}", body.latex),
            &m.omega[i],
        );
        let i_alpha =
            body.inertia_times(b, &name("ia"), &format!(r"\alpha^{}", body.latex), &alpha);
        let moment = b.vector(
            &name("hdot"),
            &format!(r"\dot H^{}", body.latex),
            vec::add(&i_alpha, &vec::cross(&m.omega[i], &i_omega)),
        );
        let mut i_w = Vec::new();
        for (r, &k) in dependent.independent.iter().enumerate() {
            let name = format!("iW{}_{}", body.name, dependent.names[k].0);
            let latex = format!("W^{}_{{{}}}", body.latex, dependent.names[k].1);
            i_w.push(body.inertia_times(b, &name, &latex, &m.w_ind[i][r]));
        }
        for r in 0..n {
            let (vr, wr) = (&m.v_ind[i][r], &m.w_ind[i][r]);
            forcing[r] += &body.mass * &g * &vr[2]
                - &body.mass * vec::dot(&accel, vr)
                - vec::dot(&moment, wr);
            for s in r..n {
                mass[r][s] += &body.mass * vec::dot(vr, &m.v_ind[i][s]) + vec::dot(wr, &i_w[s]);
            }
        }
        energy += &body.mass * vec::dot(&m.velocity[i], &m.velocity[i]) / Atom::num(2)
            + vec::dot(&m.omega[i], &i_omega) / Atom::num(2)
            - &body.mass * &g * &body.centre[2];
    }
    for (r, t) in inputs.torques.iter().take(3).enumerate() {
        forcing[r] += var(*t);
    }
    // Each joint's torque, spring and damper act between the parent and
    // the child, whose relative angular velocity is the joint's rate along
    // its axis; the spring's energy is k q² / 2.
    for (e, j) in inputs.jointed.iter().enumerate() {
        let q = crate::models::quantity;
        let optional = |name: Option<&str>| name.map_or(Ok(Atom::num(0)), q);
        let (k, c) = (optional(j.joint.stiffness)?, optional(j.joint.damping)?);
        if let Some(t) = j.torque {
            forcing[3 + e] += var(t);
        }
        forcing[3 + e] -= &k * var(j.angle) + &c * &u[3 + e];
        energy += &k * var(j.angle).pow(Atom::num(2)) / Atom::num(2);
    }
    Ok(Kinetics {
        mass,
        forcing,
        energy,
    })
}

/// Kane's mass matrix (its upper triangle), forcing, and the energy.
struct Kinetics {
    mass: Vec<Vec<Atom>>,
    forcing: Vec<Atom>,
    energy: Atom,
}

/// The mass matrix, the forcing and the energy, named.
fn named_outputs(b: &mut Builder, k: Kinetics) -> Kinetics {
    let Kinetics {
        mass,
        forcing,
        energy,
    } = k;
    let n = forcing.len();
    let mut named_mass: Vec<Vec<Atom>> = vec![vec![Atom::num(0); n]; n];
    for r in 0..n {
        for s in r..n {
            let e = b.named(
                &format!("m{}{}", r + 1, s + 1),
                &format!("M_{{{}{}}}", r + 1, s + 1),
                mass[r][s].clone(),
            );
            named_mass[r][s] = e.clone();
            named_mass[s][r] = e;
        }
    }
    let forcing = (0..n)
        .map(|r| {
            b.named(
                &format!("f{}", r + 1),
                &format!("F_{{{}}}", r + 1),
                forcing[r].clone(),
            )
        })
        .collect();
    let energy = b.named("energy", "E", energy);
    Kinetics {
        mass: named_mass,
        forcing,
        energy,
    }
}

/// Builds the program, step by step in the order of the module's
/// description.
pub fn build(b: &mut Builder, inputs: &Inputs) -> Result<Model, String> {
    let o = orientations(b, inputs);
    let p = positions(b, inputs, &o)?;
    let contact = front_contact(b, inputs, &o, &p.front_centre)?;
    let rates = inputs.rates();
    let angular = angular_partials(&o, &inputs.jointed, rates);
    let names = inputs.rate_names();
    let (w_r, w_b, w_h) = (&angular[0], &angular[1], &angular[2]);
    let at_p = zeros(rates);
    let v_rc = partials(b, &names, "R", &at_p, w_r, &p.rear_centre);
    let v_bc = partials(
        b,
        &names,
        "B",
        &v_rc,
        w_b,
        &vec::sub(&p.frame_centre, &p.rear_centre),
    );
    let v_s = partials(
        b,
        &names,
        "S",
        &v_rc,
        w_b,
        &vec::sub(&p.steer_point, &p.rear_centre),
    );
    let v_hc = partials(
        b,
        &names,
        "H",
        &v_s,
        w_h,
        &vec::sub(&p.fork_centre, &p.steer_point),
    );
    let v_fc = partials(
        b,
        &names,
        "F",
        &v_s,
        w_h,
        &vec::sub(&p.front_centre, &p.steer_point),
    );
    let v_q = partials(b, &names, "Q", &v_fc, &angular[3], &contact.to_contact);
    let dependent = dependent_rates(b, inputs, &contact.gradient, &v_q);
    // Each jointed body: from a point of its parent (the rear wheel's
    // centre on B, the steer axis's point on H) to the joint's point, then
    // to its mass centre on it.
    let mut v_jointed = Vec::new();
    for (e, (j, (hinge, centre))) in inputs.jointed.iter().zip(&p.jointed).enumerate() {
        let (from, origin, w) = if j.parent == 1 {
            (&v_rc, &p.rear_centre, w_b)
        } else {
            (&v_s, &p.steer_point, w_h)
        };
        let point = j.point_name().to_uppercase();
        let v_j = partials(b, &names, &point, from, w, &vec::sub(hinge, origin));
        let letter = j.body.letter;
        v_jointed.push(partials(
            b,
            &names,
            letter,
            &v_j,
            &angular[4 + e],
            &vec::sub(centre, hinge),
        ));
    }
    let bodies = bodies(b, inputs, &o, &p)?;
    let mut linear = vec![&v_rc, &v_bc, &v_hc, &v_fc];
    linear.extend(v_jointed.iter());
    let m = motion(b, inputs, &bodies, &dependent, &linear, &angular);
    let (v_p, x_p_d, y_p_d) = rear_contact(b, inputs, &m.velocity[0], &dependent.yaw_rate)?;
    let vq_independent = dependent.independent(b, "viQ", "V^Q", &v_q);
    let front_contact_velocity = total(b, inputs, "velQ", "v^Q", &vq_independent);
    let unnamed = kinetics(b, inputs, &bodies, &m, &dependent)?;
    let kinetics = named_outputs(b, unnamed);
    Ok(Model {
        residual: contact.point[2].clone(),
        residual_gradient: contact.gradient.clone(),
        front_point: [contact.point[0].clone(), contact.point[1].clone()],
        front_heading: contact.heading.clone(),
        front_upright: contact.upright.clone(),
        rates: [
            x_p_d,
            y_p_d,
            dependent.yaw_rate.clone(),
            dependent.pitch_rate.clone(),
            dependent.spin_rate.clone(),
        ],
        mass: kinetics.mass,
        forcing: kinetics.forcing,
        energy: kinetics.energy,
        front_contact_velocity,
        rear_contact_velocity: v_p,
    })
}
