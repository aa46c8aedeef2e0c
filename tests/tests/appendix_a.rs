//! The generated closed forms against the hand-written Appendix A.

use whipple_generated::{Parameters, closed_forms};
use whipple_tests::{ENTRY_NAMES, RandomBicycles, Space, appendix_a, relative_difference};

const TOLERANCE: f64 = 1e-12;
const BICYCLES: usize = 10_000;

/// How a difference between two evaluations is measured.
#[derive(Clone, Copy)]
enum Measure {
    /// Relative to the entry itself.
    Entry,
    /// Relative to the entry, but never to less than 1e-3 of the largest
    /// entry of the same matrix. Some entries nearly cancel on some valid
    /// bicycles (S_A = m_A u_A + μ m_T x_T is one), and two evaluations of
    /// the same closed form that multiply in another order then differ by
    /// more than 1e-12 of the tiny result, whichever is right.
    Guarded,
}

/// The largest relative difference per entry over `bicycles`, and the
/// forward-speed inertia's.
fn worst(bicycles: impl IntoIterator<Item = Parameters>, measure: Measure) -> ([[f64; 4]; 4], f64) {
    let mut worst = [[0.0f64; 4]; 4];
    let mut forward = 0.0f64;
    for p in bicycles {
        let generated = closed_forms::canonical(&p);
        let hand = appendix_a::canonical(&p);
        for m in 0..4 {
            let scale = hand[m].iter().fold(0.0f64, |a, b| a.max(b.abs()));
            for k in 0..4 {
                let d = match measure {
                    Measure::Entry => relative_difference(generated[m][k], hand[m][k]),
                    Measure::Guarded => {
                        let d = (generated[m][k] - hand[m][k]).abs();
                        let floor = 1e-3 * scale;
                        if d == 0.0 {
                            0.0
                        } else {
                            d / generated[m][k].abs().max(hand[m][k].abs()).max(floor)
                        }
                    }
                };
                worst[m][k] = worst[m][k].max(d);
            }
        }
        forward = forward.max(relative_difference(
            p.forward_inertia(),
            appendix_a::forward_inertia(&p),
        ));
    }
    (worst, forward)
}

fn report(label: &str, (worst, forward): ([[f64; 4]; 4], f64)) {
    println!("{label}: max relative difference per entry, generated vs Appendix A");
    for m in 0..4 {
        for k in 0..4 {
            println!("  {:6} {:.3e}", ENTRY_NAMES[m][k], worst[m][k]);
            assert!(
                worst[m][k] <= TOLERANCE,
                "{label}: {} differs by {:e} (> {TOLERANCE:e})",
                ENTRY_NAMES[m][k],
                worst[m][k]
            );
        }
    }
    println!("  m_θR   {forward:.3e}");
    assert!(
        forward <= TOLERANCE,
        "{label}: (5.2) differs by {forward:e}"
    );
    let overall = worst.iter().flatten().fold(forward, |a, &b| a.max(b));
    println!("{label}: overall max relative difference {overall:.3e}");
}

#[test]
fn benchmark_bicycle_matches_appendix_a() {
    report(
        "benchmark",
        worst([Parameters::benchmark()], Measure::Entry),
    );
}

/// Checks `bicycles` with the guarded measure and prints, for information,
/// the plain entrywise figure too.
fn check_random(label: &str, bicycles: impl Fn() -> RandomBicycles) {
    let (entrywise, forward) = worst(bicycles().take(BICYCLES), Measure::Entry);
    let plain = entrywise.iter().flatten().fold(forward, |a, &b| a.max(b));
    println!("{label}: plain entrywise max relative difference {plain:.3e} (information)");
    report(
        &format!("{label}, guarded"),
        worst(bicycles().take(BICYCLES), Measure::Guarded),
    );
}

#[test]
fn random_typical_bicycles_match_appendix_a() {
    check_random(&format!("{BICYCLES} typical bicycles"), || {
        RandomBicycles::new(Space::Typical, 2007)
    });
}

#[test]
fn random_extreme_bicycles_match_appendix_a() {
    check_random(&format!("{BICYCLES} extreme bicycles"), || {
        RandomBicycles::new(Space::Extreme, 1955)
    });
}

#[test]
fn per_entry_functions_agree_with_canonical() {
    type Entry = fn(&Parameters) -> f64;
    let entries: [[Entry; 4]; 4] = [
        [
            closed_forms::m_phi_phi,
            closed_forms::m_phi_delta,
            closed_forms::m_delta_phi,
            closed_forms::m_delta_delta,
        ],
        [
            closed_forms::c1_phi_phi,
            closed_forms::c1_phi_delta,
            closed_forms::c1_delta_phi,
            closed_forms::c1_delta_delta,
        ],
        [
            closed_forms::k0_phi_phi,
            closed_forms::k0_phi_delta,
            closed_forms::k0_delta_phi,
            closed_forms::k0_delta_delta,
        ],
        [
            closed_forms::k2_phi_phi,
            closed_forms::k2_phi_delta,
            closed_forms::k2_delta_phi,
            closed_forms::k2_delta_delta,
        ],
    ];
    for p in RandomBicycles::new(Space::Extreme, 5).take(100) {
        let all = closed_forms::canonical(&p);
        let k = p.canonical();
        let matrices = [k.m, k.c1, k.k0, k.k2];
        for m in 0..4 {
            for i in 0..4 {
                assert_eq!(entries[m][i](&p), all[m][i], "{}", ENTRY_NAMES[m][i]);
                assert_eq!(
                    matrices[m][(i / 2, i % 2)],
                    all[m][i],
                    "{}",
                    ENTRY_NAMES[m][i]
                );
            }
        }
    }
}

#[test]
fn random_bicycles_are_physically_valid() {
    let typical = RandomBicycles::new(Space::Typical, 2007).take(BICYCLES);
    for p in typical.chain(RandomBicycles::new(Space::Extreme, 1955).take(BICYCLES)) {
        assert!(p.w > 0.0 && p.r_r > 0.0 && p.r_f > 0.0);
        assert!(p.lambda.abs() < std::f64::consts::FRAC_PI_2);
        assert!(p.m_r > 0.0 && p.m_b > 0.0 && p.m_h > 0.0 && p.m_f > 0.0);
        assert!(p.z_b < 0.0 && p.z_h < 0.0);
        assert!(p.i_ryy <= 2.0 * p.i_rxx && p.i_fyy <= 2.0 * p.i_fxx);
        for (xx, yy, zz, xz) in [
            (p.i_bxx, p.i_byy, p.i_bzz, p.i_bxz),
            (p.i_hxx, p.i_hyy, p.i_hzz, p.i_hxz),
        ] {
            assert!(xx > 0.0 && yy > 0.0 && zz > 0.0 && xx * zz - xz * xz > 0.0);
            // Principal moments in the x–z plane, then the triangle inequality.
            let mean = (xx + zz) / 2.0;
            let radius = (((xx - zz) / 2.0).powi(2) + xz * xz).sqrt();
            let (a, b) = (mean + radius, mean - radius);
            let eps = 1e-12 * (a + b + yy);
            assert!(a <= b + yy + eps && b <= a + yy + eps && yy <= a + b + eps);
        }
    }
}
