//! Appendix A's matrix entries, (A.20)–(A.26), and the forward-speed
//! inertia (5.2), transcribed from the paper's Appendix A in terms of the
//! intermediate quantities (A.1)–(A.19) of [`crate::model::intermediates::INTERMEDIATES`].
//! They are what both derivations are proven equal to; nothing is derived
//! from them.

/// `[M, C1, K0, K2]`, each row-major (φφ, φδ, δφ, δδ).
pub const ENTRIES: [[&str; 4]; 4] = [
    [
        "I_Txx",
        "I_Alx + mu*I_Txz",
        "I_Alx + mu*I_Txz",
        "I_All + 2*mu*I_Alz + mu^2*I_Tzz",
    ],
    [
        "0",
        "mu*S_T + S_F*cos(lambda) + I_Txz/w*cos(lambda) - mu*m_T*z_T",
        "-(mu*S_T + S_F*cos(lambda))",
        "I_Alz/w*cos(lambda) + mu*(S_A + I_Tzz/w*cos(lambda))",
    ],
    ["m_T*z_T", "-S_A", "-S_A", "-S_A*sin(lambda)"],
    [
        "0",
        "(S_T - m_T*z_T)*cos(lambda)/w",
        "0",
        "(S_A + S_F*sin(lambda))*cos(lambda)/w",
    ],
];

/// (5.2): [r_R² m_T + I_Ryy + (r_R/r_F)² I_Fyy] θ̈_R = T_θR.
pub const FORWARD_INERTIA: &str = "r_R^2*m_T + I_Ryy + (r_R/r_F)^2*I_Fyy";
