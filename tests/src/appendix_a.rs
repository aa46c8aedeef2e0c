//! A hand-written transcription of Appendix A of Meijaard et al. (2007),
//! (A.1)–(A.26), typed from the paper (its OCR errors corrected) and
//! independent of the derivation: the reference the generated closed forms
//! are compared with.

use whipple_generated::Parameters;

/// The intermediate quantities (A.1)–(A.19).
#[derive(Debug, Clone, Copy)]
pub struct Quantities {
    pub m_t: f64,
    pub x_t: f64,
    pub z_t: f64,
    pub i_txx: f64,
    pub i_txz: f64,
    pub i_tzz: f64,
    pub m_a: f64,
    pub x_a: f64,
    pub z_a: f64,
    pub i_axx: f64,
    pub i_axz: f64,
    pub i_azz: f64,
    pub u_a: f64,
    pub i_all: f64,
    pub i_alx: f64,
    pub i_alz: f64,
    pub mu: f64,
    pub s_r: f64,
    pub s_f: f64,
    pub s_t: f64,
    pub s_a: f64,
}

/// (A.1) total mass.
pub fn m_t(p: &Parameters) -> f64 {
    p.m_r + p.m_b + p.m_h + p.m_f
}

/// (A.2) total centre of mass, x.
pub fn x_t(p: &Parameters) -> f64 {
    (p.x_b * p.m_b + p.x_h * p.m_h + p.w * p.m_f) / m_t(p)
}

/// (A.3) total centre of mass, z.
pub fn z_t(p: &Parameters) -> f64 {
    (-p.r_r * p.m_r + p.z_b * p.m_b + p.z_h * p.m_h - p.r_f * p.m_f) / m_t(p)
}

/// (A.4) total inertia about P, xx.
pub fn i_txx(p: &Parameters) -> f64 {
    p.i_rxx
        + p.i_bxx
        + p.i_hxx
        + p.i_fxx
        + p.m_r * p.r_r * p.r_r
        + p.m_b * p.z_b * p.z_b
        + p.m_h * p.z_h * p.z_h
        + p.m_f * p.r_f * p.r_f
}

/// (A.5) total inertia about P, xz.
pub fn i_txz(p: &Parameters) -> f64 {
    p.i_bxz + p.i_hxz - p.m_b * p.x_b * p.z_b - p.m_h * p.x_h * p.z_h + p.m_f * p.w * p.r_f
}

/// (A.6) the wheels are axisymmetric: (I_Rzz, I_Fzz) = (I_Rxx, I_Fxx).
pub fn wheel_zz(p: &Parameters) -> (f64, f64) {
    (p.i_rxx, p.i_fxx)
}

/// (A.7) total inertia about P, zz.
pub fn i_tzz(p: &Parameters) -> f64 {
    let (i_rzz, i_fzz) = wheel_zz(p);
    i_rzz
        + p.i_bzz
        + p.i_hzz
        + i_fzz
        + p.m_b * p.x_b * p.x_b
        + p.m_h * p.x_h * p.x_h
        + p.m_f * p.w * p.w
}

/// (A.8) front assembly mass.
pub fn m_a(p: &Parameters) -> f64 {
    p.m_h + p.m_f
}

/// (A.9) front assembly centre of mass (x_A, z_A).
pub fn centre_a(p: &Parameters) -> (f64, f64) {
    let m_a = m_a(p);
    (
        (p.x_h * p.m_h + p.w * p.m_f) / m_a,
        (p.z_h * p.m_h - p.r_f * p.m_f) / m_a,
    )
}

/// (A.10) front assembly inertia about its centre of mass, xx.
pub fn i_axx(p: &Parameters) -> f64 {
    let (_, z_a) = centre_a(p);
    p.i_hxx + p.i_fxx + p.m_h * (p.z_h - z_a).powi(2) + p.m_f * (p.r_f + z_a).powi(2)
}

/// (A.11) front assembly inertia about its centre of mass, xz.
pub fn i_axz(p: &Parameters) -> f64 {
    let (x_a, z_a) = centre_a(p);
    p.i_hxz - p.m_h * (p.x_h - x_a) * (p.z_h - z_a) + p.m_f * (p.w - x_a) * (p.r_f + z_a)
}

/// (A.12) front assembly inertia about its centre of mass, zz.
pub fn i_azz(p: &Parameters) -> f64 {
    let (x_a, _) = centre_a(p);
    let (_, i_fzz) = wheel_zz(p);
    p.i_hzz + i_fzz + p.m_h * (p.x_h - x_a).powi(2) + p.m_f * (p.w - x_a).powi(2)
}

/// (A.13) distance of the front assembly centre of mass from the steer axis.
pub fn u_a(p: &Parameters) -> f64 {
    let (x_a, z_a) = centre_a(p);
    (x_a - p.w - p.c) * p.lambda.cos() - z_a * p.lambda.sin()
}

/// (A.14) front assembly inertia about the steer axis.
pub fn i_all(p: &Parameters) -> f64 {
    let (s, c) = p.lambda.sin_cos();
    m_a(p) * u_a(p).powi(2) + i_axx(p) * s * s + 2.0 * i_axz(p) * s * c + i_azz(p) * c * c
}

/// (A.15) front assembly product of inertia, steer axis and x.
pub fn i_alx(p: &Parameters) -> f64 {
    let (_, z_a) = centre_a(p);
    -m_a(p) * u_a(p) * z_a + i_axx(p) * p.lambda.sin() + i_axz(p) * p.lambda.cos()
}

/// (A.16) front assembly product of inertia, steer axis and z.
pub fn i_alz(p: &Parameters) -> f64 {
    let (x_a, _) = centre_a(p);
    m_a(p) * u_a(p) * x_a + i_axz(p) * p.lambda.sin() + i_azz(p) * p.lambda.cos()
}

/// (A.17) ratio of mechanical trail to wheelbase.
pub fn mu(p: &Parameters) -> f64 {
    p.c / p.w * p.lambda.cos()
}

/// (A.18) gyrostatic coefficients (S_R, S_F, S_T).
pub fn gyrostatic(p: &Parameters) -> (f64, f64, f64) {
    let (s_r, s_f) = (p.i_ryy / p.r_r, p.i_fyy / p.r_f);
    (s_r, s_f, s_r + s_f)
}

/// (A.19) static moment term.
pub fn s_a(p: &Parameters) -> f64 {
    m_a(p) * u_a(p) + mu(p) * m_t(p) * x_t(p)
}

impl Quantities {
    pub fn new(p: &Parameters) -> Self {
        let (x_a, z_a) = centre_a(p);
        let (s_r, s_f, s_t) = gyrostatic(p);
        Quantities {
            m_t: m_t(p),
            x_t: x_t(p),
            z_t: z_t(p),
            i_txx: i_txx(p),
            i_txz: i_txz(p),
            i_tzz: i_tzz(p),
            m_a: m_a(p),
            x_a,
            z_a,
            i_axx: i_axx(p),
            i_axz: i_axz(p),
            i_azz: i_azz(p),
            u_a: u_a(p),
            i_all: i_all(p),
            i_alx: i_alx(p),
            i_alz: i_alz(p),
            mu: mu(p),
            s_r,
            s_f,
            s_t,
            s_a: s_a(p),
        }
    }
}

/// (A.20) mass matrix M, row-major (φφ, φδ, δφ, δδ).
pub fn mass(p: &Parameters) -> [f64; 4] {
    let q = Quantities::new(p);
    let m_pd = q.i_alx + q.mu * q.i_txz;
    [
        q.i_txx,
        m_pd,
        m_pd,
        q.i_all + 2.0 * q.mu * q.i_alz + q.mu * q.mu * q.i_tzz,
    ]
}

/// (A.22) gravity stiffness K0.
pub fn k0(p: &Parameters) -> [f64; 4] {
    let q = Quantities::new(p);
    [q.m_t * q.z_t, -q.s_a, -q.s_a, -q.s_a * p.lambda.sin()]
}

/// (A.24) velocity stiffness K2.
pub fn k2(p: &Parameters) -> [f64; 4] {
    let q = Quantities::new(p);
    let (s, c) = p.lambda.sin_cos();
    [
        0.0,
        (q.s_t - q.m_t * q.z_t) * c / p.w,
        0.0,
        (q.s_a + q.s_f * s) * c / p.w,
    ]
}

/// (A.26) velocity damping C1.
pub fn c1(p: &Parameters) -> [f64; 4] {
    let q = Quantities::new(p);
    let c = p.lambda.cos();
    [
        0.0,
        q.mu * q.s_t + q.s_f * c + q.i_txz / p.w * c - q.mu * q.m_t * q.z_t,
        -(q.mu * q.s_t + q.s_f * c),
        q.i_alz / p.w * c + q.mu * (q.s_a + q.i_tzz / p.w * c),
    ]
}

/// M, C1, K0, K2 in the generated code's order.
pub fn canonical(p: &Parameters) -> [[f64; 4]; 4] {
    [mass(p), c1(p), k0(p), k2(p)]
}

/// (5.2) the forward-speed equation's inertia.
pub fn forward_inertia(p: &Parameters) -> f64 {
    p.r_r * p.r_r * m_t(p) + p.i_ryy + (p.r_r / p.r_f).powi(2) * p.i_fyy
}
