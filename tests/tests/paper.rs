//! The generated closed forms against the paper's numbers, (6.1)–(6.4),
//! for the benchmark bicycle of Table 1.

use whipple_generated::Parameters;

const TOLERANCE: f64 = 1e-13;

fn check(name: &str, got: nalgebra::Matrix2<f64>, paper: [[f64; 2]; 2]) {
    for (r, row) in paper.iter().enumerate() {
        for (c, &expected) in row.iter().enumerate() {
            let diff = (got[(r, c)] - expected).abs();
            println!(
                "{name}[{r}{c}] = {:.14} (paper {expected:.14}, |diff| {diff:.1e})",
                got[(r, c)]
            );
            assert!(
                diff <= TOLERANCE,
                "{name}[{r}{c}]: {} vs paper {expected}",
                got[(r, c)]
            );
        }
    }
}

#[test]
fn benchmark_matrices_match_equations_6_1_to_6_4() {
    let k = Parameters::benchmark().canonical();
    // (6.1)
    check(
        "M",
        k.m,
        [
            [80.81722, 2.31941332208709],
            [2.31941332208709, 0.29784188199686],
        ],
    );
    // (6.2)
    check(
        "K0",
        k.k0,
        [
            [-80.95, -2.59951685249872],
            [-2.59951685249872, -0.80329488458618],
        ],
    );
    // (6.3)
    check(
        "K2",
        k.k2,
        [[0.0, 76.59734589573222], [0.0, 2.65431523794604]],
    );
    // (6.4)
    check(
        "C1",
        k.c1,
        [
            [0.0, 33.86641391492494],
            [-0.85035641456978, 1.68540397397560],
        ],
    );
}

#[test]
fn benchmark_structural_zeros_are_exact() {
    let k = Parameters::benchmark().canonical();
    assert_eq!(k.c1[(0, 0)], 0.0);
    assert_eq!(k.k2[(0, 0)], 0.0);
    assert_eq!(k.k2[(1, 0)], 0.0);
    assert_eq!(k.m[(0, 1)], k.m[(1, 0)]);
    assert_eq!(k.k0[(0, 1)], k.k0[(1, 0)]);
}

#[test]
fn benchmark_parameters_are_table_1() {
    let p = Parameters::benchmark();
    assert_eq!(p.lambda, std::f64::consts::PI / 10.0);
    assert_eq!((p.w, p.c, p.g), (1.02, 0.08, 9.81));
    assert_eq!((p.x_b, p.z_b, p.m_b), (0.3, -0.9, 85.0));
    assert_eq!((p.i_hxx, p.i_hxz), (0.05892, -0.00756));
    // (5.2) for the benchmark: r_R² m_T + I_Ryy + (r_R/r_F)² I_Fyy.
    let expected = 0.09 * 94.0 + 0.12 + (0.3f64 / 0.35).powi(2) * 0.28;
    assert!((p.forward_inertia() - expected).abs() < 1e-13);
}
