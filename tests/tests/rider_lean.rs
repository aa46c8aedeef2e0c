//! The emitted leaning-rider closed forms (`whipple_generated::RiderLean`)
//! against BicycleParameters' MooreRiderLean2012Model, the linear
//! equations extracted from the code of Moore's 2012 dissertation (numbers
//! only), on its one published set, Jason on the Browser: its state matrix
//! reduced to roll, steer and rider lean at seven speeds, without and with
//! passive lean stiffness and damping (`tests/reference/mooreriderlean2012.py`
//! wrote the file). Moore's parameters are put in the model's terms here
//! from his definitions (dissertation, "Equations of motion" and "Leaning
//! rider extension"): the rear frame's axes c are B's turned by the steer
//! axis tilt λ about y, λ solving (d1 + d3) sin λ − d2 cos λ = rF − rR; the
//! hinge is d4 below the rear wheel's centre, parallel to x; the upper
//! body's axes are the reference axes.

use nalgebra::Matrix3;
use whipple_generated::{Parameters, RiderLean};
use whipple_tests::workspace_root;

/// The model of one of the file's parameter sets.
fn from_moore(p: &serde_json::Value) -> RiderLean {
    let p = |k: &str| p[k].as_f64().unwrap_or_else(|| panic!("no {k}"));
    let (d1, d2, d3, rr, rf) = (p("d1"), p("d2"), p("d3"), p("rr"), p("rf"));
    let (a, b, k) = (d1 + d3, d2, rf - rr);
    let lambda = b.atan2(a) + (k / a.hypot(b)).asin();
    let (s, c) = lambda.sin_cos();
    let w = a * c + b * s;
    // A tensor in C (or E) axes, in B's: R I Rᵀ, R's columns ĉ1, ĉ2, ĉ3.
    let turned = |xx: f64, yy: f64, zz: f64, xz: f64| {
        let r = Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c);
        r * Matrix3::new(xx, 0.0, xz, 0.0, yy, 0.0, xz, 0.0, zz) * r.transpose()
    };
    let ib = turned(p("ic11"), p("ic22"), p("ic33"), p("ic31"));
    let ih = turned(p("ie11"), p("ie22"), p("ie33"), p("ie31"));
    let (l1, l2, l3, l4) = (p("l1"), p("l2"), p("l3"), p("l4"));
    let z_j = -rr + p("d4");
    RiderLean {
        bicycle: Parameters {
            w,
            c: d1 * c + s * (rr + d1 * s) / c - w,
            lambda,
            g: p("g"),
            r_r: rr,
            m_r: p("md"),
            i_rxx: p("id11"),
            i_ryy: p("id22"),
            x_b: l1 * c + l2 * s,
            z_b: -rr - l1 * s + l2 * c,
            m_b: p("mc"),
            i_bxx: ib[(0, 0)],
            i_byy: ib[(1, 1)],
            i_bzz: ib[(2, 2)],
            i_bxz: ib[(0, 2)],
            x_h: w + l3 * c + l4 * s,
            z_h: -rf - l3 * s + l4 * c,
            m_h: p("me"),
            i_hxx: ih[(0, 0)],
            i_hyy: ih[(1, 1)],
            i_hzz: ih[(2, 2)],
            i_hxz: ih[(0, 2)],
            r_f: rf,
            m_f: p("mf"),
            i_fxx: p("if11"),
            i_fyy: p("if22"),
        },
        m_g: p("mg"),
        x_g: p("l5"),
        z_g: z_j + p("l6"),
        i_gxx: p("ig11"),
        i_gyy: p("ig22"),
        i_gzz: p("ig33"),
        i_gxz: p("ig31"),
        x_j: 0.0,
        z_j,
        k_r: p("k9"),
        c_r: p("c9"),
    }
}

#[test]
fn the_leaning_rider_matches_bicycleparameters() {
    let path = workspace_root().join("tests/reference/mooreriderlean2012-browserjason.json");
    let text = std::fs::read_to_string(&path).expect("the reference file");
    let reference: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let mut worst = 0.0f64;
    for case in reference["cases"].as_array().expect("cases") {
        let model = from_moore(&case["parameters"]);
        let k = model.canonical();
        let g = model.bicycle.g;
        let inverse = k.m.try_inverse().expect("M is regular");
        for (i, v) in case["speeds"].as_array().unwrap().iter().enumerate() {
            let v = v.as_f64().unwrap();
            let stiffness = -inverse * (k.k0 * g + k.k2 * (v * v) + k.ks);
            let damping = -inverse * (k.c1 * v + k.c0);
            let theirs = &case["reduced_state_matrices"][i];
            for row in 0..3 {
                for col in 0..3 {
                    let pairs = [
                        (stiffness[(row, col)], &theirs[3 + row][col]),
                        (damping[(row, col)], &theirs[3 + row][3 + col]),
                    ];
                    for (ours, want) in pairs {
                        let want = want.as_f64().unwrap();
                        let d = (ours - want).abs() / want.abs().max(1.0);
                        worst = worst.max(d);
                        assert!(
                            d < 1e-9,
                            "v = {v}, row {row}, column {col}: {ours} vs {want}"
                        );
                    }
                }
            }
        }
    }
    println!("the leaning rider against BicycleParameters: worst {worst:.1e}");
}

#[test]
fn locked_the_leaning_rider_is_the_whipple_of_the_lumped_frames() {
    // Numerically, on the same bicycle: B and G combined into one rear
    // frame, the Whipple's closed forms give the lean–steer block.
    let path = workspace_root().join("tests/reference/mooreriderlean2012-browserjason.json");
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let model = from_moore(&reference["cases"][1]["parameters"]);
    let (b, m) = (model.bicycle, model.m_g + model.bicycle.m_b);
    let (x, z) = (
        (b.m_b * b.x_b + model.m_g * model.x_g) / m,
        (b.m_b * b.z_b + model.m_g * model.z_g) / m,
    );
    let moved = |mass: f64, dx: f64, dz: f64| {
        (
            mass * dz * dz,
            mass * (dx * dx + dz * dz),
            mass * dx * dx,
            -mass * dx * dz,
        )
    };
    let (bx, by, bz, bxz) = moved(b.m_b, b.x_b - x, b.z_b - z);
    let (gx, gy, gz, gxz) = moved(model.m_g, model.x_g - x, model.z_g - z);
    let lumped = Parameters {
        m_b: m,
        x_b: x,
        z_b: z,
        i_bxx: b.i_bxx + model.i_gxx + bx + gx,
        i_byy: b.i_byy + model.i_gyy + by + gy,
        i_bzz: b.i_bzz + model.i_gzz + bz + gz,
        i_bxz: b.i_bxz + model.i_gxz + bxz + gxz,
        ..b
    };
    let (k, w) = (model.canonical(), lumped.canonical());
    for (ours, whipple) in [(k.m, w.m), (k.c1, w.c1), (k.k0, w.k0), (k.k2, w.k2)] {
        for i in 0..2 {
            for j in 0..2 {
                let d = (ours[(i, j)] - whipple[(i, j)]).abs() / whipple[(i, j)].abs().max(1.0);
                assert!(
                    d < 1e-12,
                    "({i}, {j}): {} vs {}",
                    ours[(i, j)],
                    whipple[(i, j)]
                );
            }
        }
    }
}
