//! Moore's principal parameterization, independently: random valid sets
//! over wide ranges, and the conversion to the benchmark parameters
//! written from its definition with nalgebra (the inertia tensor turned by
//! a rotation matrix, the rear frame combined by the parallel-axis theorem
//! about the combined mass centre), not from the derived code.

use nalgebra::{Matrix3, Vector3};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use whipple_generated::{Parameters, Principal};

/// Random principal parameter sets: toy to giant scales, angles over
/// (−π/2, π/2) and beyond, a massless rider now and then, radii of
/// gyration within the triangle inequality.
pub struct RandomPrincipal {
    rng: SmallRng,
}

impl RandomPrincipal {
    pub fn new(seed: u64) -> Self {
        RandomPrincipal {
            rng: SmallRng::seed_from_u64(seed),
        }
    }

    /// Radii of gyration (k_aa, k_yy, k_bb) whose squares obey the
    /// triangle inequality.
    fn gyration(&mut self, scale: f64) -> [f64; 3] {
        let a = scale * self.rng.random_range(0.1..1.0);
        let b = scale * self.rng.random_range(0.1..1.0);
        let y2_max = a * a + b * b;
        let y2_min = (a * a - b * b).abs();
        let y2 = y2_min + self.rng.random_range(0.0..1.0) * (y2_max - y2_min);
        [a, y2.sqrt(), b]
    }
}

impl Iterator for RandomPrincipal {
    type Item = Principal;

    fn next(&mut self) -> Option<Principal> {
        let s = 10f64.powf(self.rng.random_range(-2.0..2.0));
        let m = 10f64.powf(self.rng.random_range(-2.0..3.0));
        let r = &mut self.rng;
        let w = s * r.random_range(0.5..1.5);
        let (r_r, r_f) = (s * r.random_range(0.1..0.5), s * r.random_range(0.1..0.5));
        let angle = |r: &mut SmallRng| r.random_range(-3.2..3.2);
        let (wheel_r, wheel_f) = (s * r.random_range(0.3..1.0), s * r.random_range(0.3..1.0));
        let rider = if r.random_range(0.0..1.0) < 0.1 {
            0.0
        } else {
            m * r.random_range(0.5..5.0)
        };
        let mut v = [0.0; 33];
        let set = |v: &mut [f64; 33], field: &str, x: f64| {
            let i = Principal::FIELDS.iter().position(|f| *f == field).unwrap();
            v[i] = x;
        };
        set(&mut v, "w", w);
        set(&mut v, "c", s * r.random_range(-0.2..0.3));
        set(&mut v, "lambda", r.random_range(-1.5..1.5));
        set(&mut v, "g", r.random_range(1.0..25.0));
        set(&mut v, "r_r", r_r);
        set(&mut v, "m_r", m * r.random_range(0.0..0.2));
        set(&mut v, "k_raa", wheel_r * r_r / 2f64.sqrt());
        set(&mut v, "k_ryy", wheel_r * r_r);
        set(&mut v, "r_f", r_f);
        set(&mut v, "m_f", m * r.random_range(0.0..0.2));
        set(&mut v, "k_faa", wheel_f * r_f / 2f64.sqrt());
        set(&mut v, "k_fyy", wheel_f * r_f);
        for (body, mass) in [
            ("d", m * r.random_range(0.1..1.0)),
            ("p", rider),
            ("h", m * r.random_range(0.01..0.3)),
        ] {
            set(&mut v, &format!("x_{body}"), s * r.random_range(-0.3..1.3));
            set(&mut v, &format!("z_{body}"), -s * r.random_range(0.1..2.0));
            set(&mut v, &format!("m_{body}"), mass);
            set(&mut v, &format!("alpha_{body}"), angle(r));
        }
        for body in ["d", "p", "h"] {
            let [a, y, b] = self.gyration(s);
            set(&mut v, &format!("k_{body}aa"), a);
            set(&mut v, &format!("k_{body}yy"), y);
            set(&mut v, &format!("k_{body}bb"), b);
        }
        Some(Principal::from_array(v))
    }
}

/// A body's central inertia tensor in x–y–z: m diag(k_aa², k_yy², k_bb²)
/// in its principal frame, whose a axis is x turned by α about y toward
/// −z (BicycleParameters' convention: the tensor rotated by −α).
fn turned(m: f64, k: [f64; 3], alpha: f64) -> Matrix3<f64> {
    let principal =
        Matrix3::from_diagonal(&Vector3::new(k[0] * k[0], k[1] * k[1], k[2] * k[2])) * m;
    let rotation = nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), -alpha);
    // The tensor in a frame turned by −α: R I Rᵀ with R the frame's
    // direction cosines, here the rotation's transpose.
    let r = rotation.matrix().transpose();
    r * principal * r.transpose()
}

/// Moves a central inertia to a point `d` from the mass centre.
fn moved(i: Matrix3<f64>, m: f64, d: Vector3<f64>) -> Matrix3<f64> {
    i + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * m
}

/// The benchmark parameters of `p`, from the definitions.
pub fn to_benchmark(p: &Principal) -> Parameters {
    let i_d = turned(p.m_d, [p.k_daa, p.k_dyy, p.k_dbb], p.alpha_d);
    let i_p = turned(p.m_p, [p.k_paa, p.k_pyy, p.k_pbb], p.alpha_p);
    let i_h = turned(p.m_h, [p.k_haa, p.k_hyy, p.k_hbb], p.alpha_h);
    let m_b = p.m_d + p.m_p;
    let (com_d, com_p) = (
        Vector3::new(p.x_d, 0.0, p.z_d),
        Vector3::new(p.x_p, 0.0, p.z_p),
    );
    let com_b = (com_d * p.m_d + com_p * p.m_p) / m_b;
    let i_b = moved(i_d, p.m_d, com_d - com_b) + moved(i_p, p.m_p, com_p - com_b);
    Parameters {
        w: p.w,
        c: p.c,
        lambda: p.lambda,
        g: p.g,
        r_r: p.r_r,
        m_r: p.m_r,
        i_rxx: p.m_r * p.k_raa * p.k_raa,
        i_ryy: p.m_r * p.k_ryy * p.k_ryy,
        x_b: com_b.x,
        z_b: com_b.z,
        m_b,
        i_bxx: i_b[(0, 0)],
        i_byy: i_b[(1, 1)],
        i_bzz: i_b[(2, 2)],
        i_bxz: i_b[(0, 2)],
        x_h: p.x_h,
        z_h: p.z_h,
        m_h: p.m_h,
        i_hxx: i_h[(0, 0)],
        i_hyy: i_h[(1, 1)],
        i_hzz: i_h[(2, 2)],
        i_hxz: i_h[(0, 2)],
        r_f: p.r_f,
        m_f: p.m_f,
        i_fxx: p.m_f * p.k_faa * p.k_faa,
        i_fyy: p.m_f * p.k_fyy * p.k_fyy,
    }
}
