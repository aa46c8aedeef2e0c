//! Shared pieces of whipple's checks: the hand-written Appendix A, random
//! physically valid bicycles, and comparison helpers.

pub mod appendix_a;
pub mod careful;
pub mod principal;

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use whipple_generated::Parameters;

/// Entry names, `[M, C1, K0, K2]`, each row-major.
pub const ENTRY_NAMES: [[&str; 4]; 4] = [
    ["M_φφ", "M_φδ", "M_δφ", "M_δδ"],
    ["C1_φφ", "C1_φδ", "C1_δφ", "C1_δδ"],
    ["K0_φφ", "K0_φδ", "K0_δφ", "K0_δδ"],
    ["K2_φφ", "K2_φδ", "K2_δφ", "K2_δδ"],
];

/// How far random bicycles stray from ordinary ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// Bicycles like the ones people ride and measure: head angles 60–87°,
    /// positive trail, rider above and ahead of the rear wheel.
    Typical,
    /// Anything physically valid: negative trail and steer axis tilt,
    /// inertia axes at any angle, light riders, low and high gravity.
    Extreme,
}

/// Physically valid random bicycles: positive masses, radii and
/// wheelbase, |λ| < π/2, positive definite frame inertias whose principal
/// moments obey the triangle inequality, wheels with I_yy ≤ 2 I_xx, and
/// frames above the ground. Deterministic for a given seed.
pub struct RandomBicycles {
    rng: SmallRng,
    space: Space,
}

impl RandomBicycles {
    pub fn new(space: Space, seed: u64) -> Self {
        RandomBicycles {
            rng: SmallRng::seed_from_u64(seed),
            space,
        }
    }

    fn pick(&mut self, typical: std::ops::Range<f64>, extreme: std::ops::Range<f64>) -> f64 {
        match self.space {
            Space::Typical => self.rng.random_range(typical),
            Space::Extreme => self.rng.random_range(extreme),
        }
    }

    /// (I_xx, I_yy, I_zz, I_xz) of a body symmetric about the x–z plane:
    /// principal moments in the plane rotated by a random angle.
    fn frame_inertia(&mut self, scale: f64) -> (f64, f64, f64, f64) {
        let a = scale * self.rng.random_range(0.05..1.0);
        let b = scale * self.rng.random_range(0.05..1.0);
        let yy = self
            .rng
            .random_range((a - b).abs()..=(a + b))
            .max(1e-3 * scale);
        let t: f64 = self.pick(-0.8..0.8, -1.5..1.5);
        let (s, c) = t.sin_cos();
        (
            a * c * c + b * s * s,
            yy,
            a * s * s + b * c * c,
            (a - b) * s * c,
        )
    }

    /// (I_xx, I_yy) of a wheel of mass `m` and radius `r`.
    fn wheel_inertia(&mut self, m: f64, r: f64) -> (f64, f64) {
        let xx = m * r * r * self.rng.random_range(0.15..0.6);
        (xx, xx * self.rng.random_range(1.0..=2.0))
    }
}

impl Iterator for RandomBicycles {
    type Item = Parameters;

    fn next(&mut self) -> Option<Parameters> {
        let w = self.pick(0.7..1.5, 0.5..1.8);
        let (r_r, r_f) = (self.pick(0.2..0.4, 0.1..0.6), self.pick(0.2..0.4, 0.1..0.6));
        let (m_r, m_f) = (self.pick(1.0..5.0, 0.3..8.0), self.pick(1.0..5.0, 0.3..8.0));
        let (i_rxx, i_ryy) = self.wheel_inertia(m_r, r_r);
        let (i_fxx, i_fyy) = self.wheel_inertia(m_f, r_f);
        let (i_bxx, i_byy, i_bzz, i_bxz) = self.frame_inertia(15.0);
        let (i_hxx, i_hyy, i_hzz, i_hxz) = self.frame_inertia(0.5);
        Some(Parameters {
            w,
            c: self.pick(0.0..0.2, -0.1..0.4),
            lambda: self.pick(0.05..0.5, -1.3..1.3),
            g: self.pick(9.7..9.9, 1.0..25.0),
            r_r,
            m_r,
            i_rxx,
            i_ryy,
            x_b: self.pick(0.2 * w..0.6 * w, -0.2 * w..w),
            z_b: -self.pick(0.6..1.3, 0.2..1.6),
            m_b: self.pick(40.0..120.0, 5.0..150.0),
            i_bxx,
            i_byy,
            i_bzz,
            i_bxz,
            x_h: self.pick(0.8 * w..w, 0.5 * w..1.2 * w),
            z_h: -self.pick(0.5..1.0, 0.2..1.4),
            m_h: self.pick(1.0..8.0, 0.5..15.0),
            i_hxx,
            i_hyy,
            i_hzz,
            i_hxz,
            r_f,
            m_f,
            i_fxx,
            i_fyy,
        })
    }
}

/// The workspace root.
pub fn workspace_root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the tests crate lies in the workspace")
        .to_path_buf()
}

/// A parameter file of `whipple/tests/data`.
pub fn data(name: &str) -> std::path::PathBuf {
    workspace_root().join("whipple/tests/data").join(name)
}

/// Whether `program --version` runs and succeeds.
pub fn have(program: &str) -> bool {
    std::process::Command::new(program)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Whether `program` is there; when it is not, CI fails and a developer's
/// machine skips with a note.
pub fn available(program: &str, package: &str) -> bool {
    if have(program) {
        return true;
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{program} is missing, and CI is set: install {package}"
    );
    println!("SKIPPED: {program} is not installed (apt-get install {package})");
    false
}

/// Runs `program` in `dir` and returns its standard output, failing with
/// all of its output if it does not succeed.
pub fn run_ok(program: &str, args: &[&str], dir: &std::path::Path) -> String {
    let out = std::process::Command::new(program)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{program} {}\n{stdout}{}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// The largest difference from (6.1)–(6.4) an example (the ctypes script,
/// the MEX gateway's check) printed.
pub fn reported_difference(out: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.starts_with("largest difference from (6.1)-(6.4):"))
        .unwrap_or_else(|| panic!("no difference reported:\n{out}"));
    line.rsplit(' ').next().unwrap().parse().unwrap()
}

/// |a − b| relative to the larger magnitude; 0 when both are 0.
pub fn relative_difference(a: f64, b: f64) -> f64 {
    let scale = a.abs().max(b.abs());
    if scale == 0.0 {
        0.0
    } else {
        (a - b).abs() / scale
    }
}

/// Bicycles for the batch paths: random ones in a number that is no
/// multiple of the chunk width, and some with λ beyond the sine kernel's
/// range or not a number (computed, as one at a time, with the library's
/// sine and cosine).
pub fn batch_bicycles() -> Vec<Parameters> {
    let mut bicycles: Vec<Parameters> = RandomBicycles::new(Space::Typical, 11)
        .take(300)
        .chain(RandomBicycles::new(Space::Extreme, 12).take(301))
        .collect();
    for (k, lambda) in [(5, 2.5), (17, -3.0), (40, f64::NAN), (41, 1e6)] {
        bicycles[k].lambda = lambda;
    }
    bicycles
}

/// What the generated C must compile cleanly under, beside its
/// optimization.
pub const STRICT_C: [&str; 5] = ["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror"];

/// The generated C (`generated/c/whipple.c`) compiled once, as an object
/// at -O2 with position-independent code and [`STRICT_C`], for every test
/// of the workspace that links it (the C driver, the ctypes library, the
/// MEX gateway, the C++ check): compiling it takes about 16 s. The object
/// lies in `dir` (a test's `CARGO_TARGET_TMPDIR`, the same for every
/// package), named by a hash of the source, the header, the flags and the
/// compiler's version, so it is compiled again when any of them changes;
/// it is written under a temporary name and renamed into place, so no
/// test sees half an object.
pub fn generated_c_object(dir: &std::path::Path) -> std::path::PathBuf {
    use std::hash::{Hash, Hasher};
    static OBJECT: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    OBJECT
        .get_or_init(|| {
            let c = workspace_root().join("generated/c");
            let source = c.join("whipple.c");
            let flags: Vec<&str> = STRICT_C.iter().copied().chain(["-O2", "-fPIC"]).collect();
            let mut hasher = std::hash::DefaultHasher::new();
            for file in [&source, &c.join("whipple.h")] {
                std::fs::read(file)
                    .unwrap_or_else(|e| panic!("cannot read {}: {e}", file.display()))
                    .hash(&mut hasher);
            }
            flags.hash(&mut hasher);
            run_ok("cc", &["--version"], &workspace_root()).hash(&mut hasher);
            std::fs::create_dir_all(dir)
                .unwrap_or_else(|e| panic!("cannot create {}: {e}", dir.display()));
            let object = dir.join(format!("whipple-c-{:016x}.o", hasher.finish()));
            if !object.exists() {
                let partial = dir.join(format!("whipple-c-{}.o.partial", std::process::id()));
                let mut args = flags.clone();
                args.extend([
                    "-c",
                    source.to_str().expect("a UTF-8 path"),
                    "-o",
                    partial.to_str().expect("a UTF-8 path"),
                ]);
                run_ok("cc", &args, dir);
                std::fs::rename(&partial, &object).expect("the object renamed into place");
            }
            object
        })
        .clone()
}
