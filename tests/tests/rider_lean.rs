//! The emitted leaning-rider closed forms (`whipple_generated::RiderLean`)
//! against BicycleParameters' MooreRiderLean2012Model, the linear
//! equations extracted from the code of Moore's 2012 dissertation (numbers
//! only), on its one published set, Jason on the Browser: its state matrix
//! reduced to roll, steer and rider lean at seven speeds, without and with
//! passive lean stiffness and damping (`tests/reference/mooreriderlean2012.py`
//! wrote the file), Moore's parameters put in the model's terms by the
//! library's conversion (`whipple::files::rider_lean_from_moore2012`).

use whipple_generated::{Parameters, RiderLean};
use whipple_tests::workspace_root;

/// The model of one of the file's parameter sets, by the library's
/// conversion of Moore's parameters.
fn from_moore(p: &serde_json::Value) -> RiderLean {
    let values =
        whipple::files::RIDER_LEAN_NAMES.map(|k| p[k].as_f64().unwrap_or_else(|| panic!("no {k}")));
    whipple::files::rider_lean_from_moore2012(&values).expect("a leaning-rider bicycle")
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

#[test]
fn leaning_rider_files_are_read_and_analysed() {
    use whipple::Validation;
    let path = whipple_tests::data("mooreriderlean2012-browserjason.yml");
    let file = whipple::files::read_rider_lean(&path, Validation::Strict)
        .expect("BicycleParameters' to_yaml");
    assert_eq!((file.model.k_r, file.model.c_r), (128.0, 50.0));
    let model = whipple::LinearModel::from(&file.model);
    let ranges = model.stable_speeds(f64::INFINITY).unwrap();
    assert_eq!(ranges.len(), 1, "{ranges:?}");
    // A Whipple reader refuses it, naming a key only it has.
    let e = whipple::Bicycle::from_path(&path).unwrap_err();
    assert_eq!(e.kind, whipple::ErrorKind::Unsupported, "{e}");
    assert!(e.to_string().contains("leaning-rider"), "{e}");
    // Bad sets: the key and the rule.
    let text = std::fs::read_to_string(&path).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (from, to, key, rule) in [
        ("  mg: 48.816\n", "  mg: -1\n", "mg", "must not be negative"),
        ("  k9: 128.0\n", "", "k9", "missing"),
        (
            "  rr: 0.340958858855\n",
            "  rr: 0.340958858855\n  IBxx: 1\n",
            "IBxx",
            "not a parameter",
        ),
        (
            "  d2: 0.4338396131640938\n",
            "  d2: 0.0\n  d3: 0.0\n",
            "d3",
            "given twice",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        let bad = dir.path().join(format!("bad-{key}.yml"));
        std::fs::write(&bad, text.replacen(from, to, 1)).unwrap();
        let e = whipple::files::read_rider_lean(&bad, Validation::Strict).unwrap_err();
        assert_eq!(e.parameter.as_deref(), Some(key), "{e}");
        assert!(
            e.to_string().contains(rule) && e.to_string().contains("bad-"),
            "{e}"
        );
    }
}
