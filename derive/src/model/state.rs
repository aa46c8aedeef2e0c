//! The state of the nonlinear bicycle, in its one order: the generated
//! `State` struct, the state arrays of the generated Rust and C, and the
//! programs' names for its angles all come from this table.

/// One state variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct StateField {
    /// The field of the generated `State` (`theta_b`).
    pub field: &'static str,
    /// The paper's symbol in Unicode (`θ_B`).
    pub unicode: &'static str,
    /// What it is, with its unit.
    pub description: &'static str,
}

const fn f(field: &'static str, unicode: &'static str, description: &'static str) -> StateField {
    StateField {
        field,
        unicode,
        description,
    }
}

/// The leaning rider's state: the Whipple bicycle's configuration and the
/// rider's lean φ_r, then the independent speeds (φ̇, δ̇, θ̇_R, φ̇_r).
pub const RIDER_STATE: [StateField; 13] = [
    STATE[0],
    STATE[1],
    STATE[2],
    STATE[3],
    STATE[4],
    STATE[5],
    STATE[6],
    STATE[7],
    f(
        "phi_r",
        "φ_r",
        "the rider's upper body's lean relative to the rear frame, rad",
    ),
    STATE[8],
    STATE[9],
    STATE[10],
    f("phi_r_dot", "φ̇_r", "the rider's lean rate, rad/s"),
];

/// The configuration (x_P, y_P, ψ, φ, θ_B, δ, θ_R, θ_F), then the
/// independent speeds (φ̇, δ̇, θ̇_R).
pub const STATE: [StateField; 11] = [
    f("x_p", "x_P", "the rear contact point's x, m"),
    f("y_p", "y_P", "the rear contact point's y, m"),
    f("psi", "ψ", "yaw, rad"),
    f("phi", "φ", "lean, rad"),
    f(
        "theta_b",
        "θ_B",
        "rear-frame pitch, rad (fixed by the front wheel touching the ground)",
    ),
    f("delta", "δ", "steer, rad"),
    f(
        "theta_r",
        "θ_R",
        "the rear wheel's rotation relative to the rear frame, rad",
    ),
    f(
        "theta_f",
        "θ_F",
        "the front wheel's rotation relative to the front frame, rad",
    ),
    f("phi_dot", "φ̇", "lean rate, rad/s"),
    f("delta_dot", "δ̇", "steer rate, rad/s"),
    f(
        "theta_r_dot",
        "θ̇_R",
        "the rear wheel's rate, rad/s (forward rolling: negative; v = −θ̇_R r_R)",
    ),
];
