//! The nonlinear equations of motion against independent references.

use whipple_generated::Parameters;
use whipple_generated::nonlinear;

/// Basu-Mandal, Chatterjee & Papadopoulos (2007), Proc. R. Soc. A 463,
/// Table 1: the benchmark bicycle at a large-angle state, in their
/// coordinates (lean ψ from the vertical, pitch φ from π, steer ψ_f, all
/// with the opposite sense to the benchmark's), and the accelerations their
/// two independent derivations agree on to 13–14 digits.
#[test]
fn basu_mandal_large_angle_state() {
    let p = Parameters::benchmark();
    let pi = std::f64::consts::PI;
    let phi = pi / 2.0 - 0.9501292851472;
    let delta = -0.2311385135743;
    let theta_b = nonlinear::pitch(&p, phi, delta, 0.0).expect("pitch");
    println!("theta_b {theta_b} expected {}", pi - 3.1257073014894);
    let state = [
        0.0,
        0.0,
        0.0,
        phi,
        theta_b,
        delta,
        0.0,
        0.0,
        -0.6068425835418,
        -0.4859824687093,
        -8.9129896614890,
    ];
    let rate = nonlinear::state_rate(&p, &state, &[0.0; 3]);
    println!("{rate:?}");
    println!(
        "expected psi_d {}, theta_b_d {}, theta_f_d {}, phi_dd {}, delta_dd {}, theta_r_dd {}, x_p_d {}",
        -0.7830033527065,
        0.0119185528069,
        -8.0133620584155,
        7.8555281128244,
        4.6198904039403,
        -1.8472554144217,
        2.6703213326046784
    );
}
