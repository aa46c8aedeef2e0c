//! Parameter files: BicycleParameters' text and YAML formats, and every
//! validation rule, each error naming the file, line, parameter and rule.

use std::path::Path;

use whipple::files::{parse_text, parse_yaml};
use whipple::{Bicycle, ErrorKind, ParameterError, Parameters};
use whipple_tests::data;

#[test]
fn all_three_formats_give_the_benchmark() {
    let benchmark = Parameters::benchmark();
    for name in [
        "benchmark.txt",
        "benchmark-flat.yml",
        "benchmark-nested.yml",
    ] {
        let set = Bicycle::from_path(data(name)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(set.parameters, benchmark, "{name}");
        assert_eq!(set.speed, Some(5.0), "{name}");
        assert_eq!(set.name.as_deref(), Some(name.split('.').next().unwrap()));
        assert_eq!(set.source, Some(data(name)));
    }
}

#[test]
fn uncertainties_are_kept() {
    let set = Bicycle::from_path(data("benchmark.txt")).unwrap();
    let i = whipple::Parameter::IBxx;
    assert_eq!(set.uncertainties[i], Some(0.1));
    assert!(set.uncertainties.0.iter().all(Option::is_some));
    assert_eq!(set.speed_uncertainty, None);
    let flat = Bicycle::from_path(data("benchmark-flat.yml")).unwrap();
    assert!(flat.uncertainties.0.iter().all(Option::is_none));
    let text = "IBxx: 9.2+/-0.25\n".to_string()
        + &std::fs::read_to_string(data("benchmark-flat.yml"))
            .unwrap()
            .replace("IBxx: 9.2\n", "");
    let set = parse_yaml(&text, None).unwrap();
    assert_eq!(set.uncertainties[i], Some(0.25));
}

#[test]
fn real_bicycles_load_and_analyse() {
    // The Bianchi Pista without rider: self-stable from its weave speed to
    // its capsize speed, like the benchmark but lower.
    let p = Bicycle::from_path(data("pista.yml")).unwrap_or_else(|e| panic!("{e}"));
    let (v_w, v_c) = (p.weave_speed().unwrap(), p.capsize_speed().unwrap());
    println!(
        "pista: weave {v_w}, capsize {v_c}, stable {:?}",
        p.stable_speeds(10.0)
    );
    assert!(3.0 < v_w && v_w < v_c && v_c < 6.0);
    assert_eq!(
        p.stable_speeds(10.0),
        vec![whipple::SpeedRange {
            low: v_w,
            high: v_c
        }]
    );
}

#[test]
fn measurement_noise_in_the_triangle_inequality_is_a_warning_with_its_margin() {
    // The Batavus Browser's published rear frame inertia (BicycleParameters'
    // benchmark-browser.yml) has principal moments 0.806, 1.316, 0.481:
    // 1.316 > 0.806 + 0.481 by 2.3 %, measurement noise.
    let b = Bicycle::from_path(data("browser.yml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(b.warnings.len(), 1, "{:?}", b.warnings);
    let w = &b.warnings[0];
    println!("{w}");
    assert_eq!((w.parameter.as_deref(), w.line), (Some("IByy"), Some(5)));
    assert!(w.message.contains("triangle inequality by 2.33 %"), "{w}");
    assert!(
        w.to_string()
            .starts_with(&format!("{}:5: IByy: ", data("browser.yml").display()))
    );
    // Beyond the noise it is an error.
    let text = std::fs::read_to_string(data("browser.yml")).unwrap();
    let e = parse_yaml(&text.replace("IByy: 1.3163960125", "IByy: 1.4"), None).unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::Physical, Some("IByy"))
    );
    assert!(e.rule.contains("by 8.8"), "{e}");
}

/// The benchmark text file with one line replaced (or appended).
fn broken(replace: &str, with: &str) -> String {
    let text = std::fs::read_to_string(data("benchmark.txt")).unwrap();
    if replace.is_empty() {
        return text + with + "\n";
    }
    assert!(text.contains(replace), "{replace}");
    text.replace(replace, with)
}

fn error(text: &str) -> ParameterError {
    let file = Path::new("bike.txt");
    parse_text(text, Some(file)).expect_err("must be refused")
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.starts_with(needle)).unwrap() + 1
}

#[test]
fn every_rule_is_enforced_with_file_line_parameter_and_rule() {
    let cases: [(&str, &str, ErrorKind, &str, &str); 18] = [
        (
            "mB = 85.0+/-0.1",
            "mB = -85.0",
            ErrorKind::Physical,
            "mB",
            "must not be negative",
        ),
        (
            "mF = 3.0+/-0.01",
            "mF = -3",
            ErrorKind::Physical,
            "mF",
            "must not be negative",
        ),
        (
            "rR = 0.3+/-0.001",
            "rR = -0.3",
            ErrorKind::Physical,
            "rR",
            "must be positive",
        ),
        // Radius 0 is a skate's only: this wheel has mass and I_yy.
        (
            "rR = 0.3+/-0.001",
            "rR = 0",
            ErrorKind::Physical,
            "rR",
            "only a skate",
        ),
        (
            "g = 9.81+/-0.01",
            "g = -9.81",
            ErrorKind::Physical,
            "g",
            "must be positive",
        ),
        (
            "w = 1.02+/-0.001",
            "w = 0.0",
            ErrorKind::Physical,
            "w",
            "must be positive",
        ),
        (
            "lam = 0.3141592653589793+/-0.0001",
            "lam = 1.6",
            ErrorKind::Physical,
            "lam",
            "(−π/2, π/2)",
        ),
        (
            "IBxz = 2.4+/-0.1",
            "IBxz = 6.0",
            ErrorKind::Physical,
            "IBxz",
            "not positive semidefinite",
        ),
        (
            "IHzz = 0.00708+/-0.0001",
            "IHzz = -0.00708",
            ErrorKind::Physical,
            "IHzz",
            "not positive semidefinite",
        ),
        (
            "IByy = 11.0+/-0.1",
            "IByy = 30.0",
            ErrorKind::Physical,
            "IByy",
            "triangle inequality",
        ),
        (
            "IRyy = 0.12+/-0.0001",
            "IRyy = 0.13",
            ErrorKind::Physical,
            "IRyy",
            "I_yy ≤ 2 I_xx",
        ),
        (
            "IFyy = 0.28+/-0.0001",
            "IFyy = 0.3",
            ErrorKind::Physical,
            "IFyy",
            "I_yy ≤ 2 I_xx",
        ),
        (
            "zB = -0.9+/-0.01",
            "zB = 0.9",
            ErrorKind::Physical,
            "zB",
            "above the ground",
        ),
        (
            "c = 0.08+/-0.001",
            "c = 0.08+/-oops",
            ErrorKind::Value,
            "c",
            "not a number",
        ),
        (
            "c = 0.08+/-0.001",
            "c = eighty",
            ErrorKind::Value,
            "c",
            "not a number",
        ),
        (
            "c = 0.08+/-0.001",
            "c = NaN",
            ErrorKind::NotFinite,
            "c",
            "not finite",
        ),
        (
            "g = 9.81+/-0.01",
            "g = inf",
            ErrorKind::NotFinite,
            "g",
            "not finite",
        ),
        (
            "",
            "IBzx = 1.0",
            ErrorKind::Unknown,
            "IBzx",
            "unknown parameter",
        ),
    ];
    for (replace, with, kind, parameter, rule) in cases {
        let text = broken(replace, with);
        let e = error(&text);
        println!("{with:36} -> {e}");
        assert_eq!(e.kind, kind, "{with}: {e}");
        assert_eq!(e.parameter.as_deref(), Some(parameter), "{with}: {e}");
        assert_eq!(
            e.file.as_deref(),
            Some(Path::new("bike.txt")),
            "{with}: {e}"
        );
        assert_eq!(e.line, Some(line_of(&text, with)), "{with}: {e}");
        assert!(e.rule.contains(rule), "{with}: {e}");
        let shown = e.to_string();
        assert!(
            shown.starts_with(&format!("bike.txt:{}: {parameter}: ", line_of(&text, with))),
            "{shown}"
        );
    }
}

#[test]
fn missing_duplicate_and_malformed() {
    let e = error(&broken("IHxx = 0.05892+/-0.0001\n", ""));
    assert_eq!(
        (e.kind, e.parameter.as_deref(), e.line),
        (ErrorKind::Missing, Some("IHxx"), None)
    );
    assert_eq!(
        e.to_string(),
        "bike.txt: IHxx: missing (the file gives 25 of the 26 benchmark parameters)"
    );

    let e = error(&broken("", "w = 1.1"));
    assert_eq!(e.kind, ErrorKind::Duplicate);
    assert!(e.rule.contains("first on line"), "{e}");

    let e = error(&broken("", "just words"));
    assert_eq!(e.kind, ErrorKind::Syntax);

    let e = Bicycle::from_path("/no/such/bike.txt").unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(
        e.to_string().starts_with("/no/such/bike.txt: cannot read"),
        "{e}"
    );
}

#[test]
fn yaml_errors_name_file_and_line() {
    let text = std::fs::read_to_string(data("benchmark-nested.yml")).unwrap();
    let e = parse_yaml(
        &text.replace("  mB: 85.0", "  mB: -1"),
        Some(Path::new("b.yml")),
    )
    .unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::Physical, Some("mB"))
    );
    assert_eq!(
        e.line,
        Some(text.lines().position(|l| l == "  mB: 85.0").unwrap() + 1)
    );
    let e = parse_yaml(&text.replace("benchmark\n", "principal\n"), None).unwrap_err();
    assert_eq!(e.parameter.as_deref(), Some("parameterization"));
    let e = parse_yaml(&text.replace("  IBxx:", "  IBqq:"), None).unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::Unknown, Some("IBqq"))
    );
}

/// BicycleParameters' published parameter files (copied into
/// `whipple/tests/data/bicycleparameters/` with its licence, by source:
/// see its README), each with what reading it must give: the warnings, or
/// the error and why.
#[test]
fn bicycleparameters_published_files() {
    use ErrorKind::*;
    // (file, Ok(warnings on these parameters) or Err((kind, parameter, rule)))
    type Expected = Result<&'static [&'static str], (ErrorKind, &'static str, &'static str)>;
    const FRONT: &[&str] = &["mH", "xH", "zH", "IHxx", "IHyy", "IHzz", "IHxz"];
    let cases: [(&str, Expected); 34] = [
        ("repository/Balanceassistv1Benchmark.txt", Ok(&[])),
        ("repository/BenchmarkBenchmark.txt", Ok(&[])),
        ("repository/BrowserBenchmark.txt", Ok(&["IByy"])),
        ("repository/BrowserinsBenchmark.txt", Ok(&[])),
        ("repository/CrescendoBenchmark.txt", Ok(&[])),
        ("repository/FisherBenchmark.txt", Ok(&[])),
        ("repository/PistaBenchmark.txt", Ok(&[])),
        // The handlebar G and the fork S measured apart: H is them combined.
        ("repository/RigidBenchmark.txt", Ok(&[])),
        ("repository/SilverBenchmark.txt", Ok(&[])), // IRzz, IFzz, yB, yH: consistent
        ("repository/YellowBenchmark.txt", Ok(&["IHxz"])),
        ("repository/YellowrevBenchmark.txt", Ok(&["IHxz"])),
        ("app-data/BenchmarkBenchmark.txt", Ok(&[])),
        ("app-data/BrowserBenchmark.txt", Ok(&["IByy"])),
        ("app-data/BrowserinsBenchmark.txt", Ok(&[])),
        ("app-data/CrescendoBenchmark.txt", Ok(&[])),
        ("app-data/FisherBenchmark.txt", Ok(&[])),
        ("app-data/PistaBenchmark.txt", Ok(&[])),
        // Rounded to three digits, G and S no longer combine to H.
        ("app-data/RigidBenchmark.txt", Ok(FRONT)),
        ("app-data/SilverBenchmark.txt", Ok(&[])),
        ("app-data/YellowBenchmark.txt", Ok(&["IHxz"])),
        ("app-data/YellowrevBenchmark.txt", Ok(&["IHxz"])),
        ("parameter-sets/benchmark-benchmark.yml", Ok(&[])), // a `description: |` block
        ("parameter-sets/benchmark-browser.yml", Ok(&["IByy"])),
        ("parameter-sets/benchmark-pista.yml", Ok(&[])),
        ("parameter-sets/benchmark-pistarider.yml", Ok(&[])),
        (
            "parameter-sets/benchmark-pistarideroptimized3ms.yml",
            Ok(&[]),
        ),
        // The two-mass skate: wheels of radius 0 with no mass and I_yy = 0.
        ("repository/TmsBenchmark.txt", Ok(&[])),
        (
            "repository/JasonBrowserBenchmark.txt",
            Err((Missing, "w", "rider")),
        ),
        (
            "repository/JasonRigidBenchmark.txt",
            Err((Missing, "w", "rider")),
        ),
        (
            "repository/JasonBalanceassistv1Benchmark.txt",
            Err((Missing, "w", "rider")),
        ),
        // Moore's principal parameterization, converted; Jason's frame D
        // breaks the triangle inequality within noise, as Browser's B does.
        ("parameter-sets/principal-browserjason.yml", Ok(&["kDyy"])),
        (
            "parameter-sets/principal-extendedoptf.yml",
            Err((Physical, "kHaa", "triangle inequality")),
        ),
        // Optimization results that no rigid body can have: I_Hyy = 0 with
        // I_Hxx, I_Hzz > 0, and a rear wheel with I_yy = 5 I_xx.
        (
            "parameter-sets/benchmark-extendedoptc.yml",
            Err((Physical, "IHxz", "triangle inequality by 831")),
        ),
        (
            "parameter-sets/benchmark-realizedopttwo.yml",
            Err((Physical, "IRyy", "I_yy ≤ 2 I_xx")),
        ),
    ];
    // Every bundled file has its case.
    let mut bundled: Vec<String> = ["repository", "app-data", "parameter-sets"]
        .iter()
        .flat_map(|folder| {
            std::fs::read_dir(data(&format!("bicycleparameters/{folder}")))
                .unwrap()
                .map(move |e| format!("{folder}/{}", e.unwrap().file_name().to_string_lossy()))
        })
        .collect();
    bundled.sort();
    let mut listed: Vec<String> = cases.iter().map(|(f, _)| f.to_string()).collect();
    listed.sort();
    assert_eq!(bundled, listed);
    for (file, expected) in cases {
        let path = data(&format!("bicycleparameters/{file}"));
        match (Bicycle::from_path(&path), expected) {
            (Ok(b), Ok(warned)) => {
                let got: Vec<_> = b
                    .warnings
                    .iter()
                    .map(|w| w.parameter.as_deref().unwrap())
                    .collect();
                assert_eq!(got, warned, "{file}: {:?}", b.warnings);
                assert!(b.capsize_speed().is_none_or(|v| v > 0.0));
                println!("{file}: loads; v_w {:?}", b.weave_speed());
            }
            (Err(e), Err((kind, parameter, rule))) => {
                println!("{file}: {e}");
                assert_eq!(
                    (e.kind, e.parameter.as_deref()),
                    (kind, Some(parameter)),
                    "{e}"
                );
                assert!(e.rule.contains(rule), "{e}");
                assert!(
                    e.to_string().starts_with(&path.display().to_string()),
                    "{e}"
                );
            }
            (got, want) => panic!("{file}: {got:?}, expected {want:?}"),
        }
    }
    // The physically impossible ones load when validation is waived, with
    // every broken rule as a warning.
    let path = data("bicycleparameters/parameter-sets/benchmark-realizedopttwo.yml");
    let b = Bicycle::from_path_with(&path, whipple::Validation::WarnOnly).unwrap();
    assert_eq!(b.warnings.len(), 1, "{:?}", b.warnings);
    assert!(
        b.weave_speed().is_some()
            || b.capsize_speed().is_some()
            || b.stable_speeds(10.0).is_empty()
    );
}

#[test]
fn constructs_bicycleparameters_writes() {
    let nested = std::fs::read_to_string(data("benchmark-nested.yml")).unwrap();
    let text = std::fs::read_to_string(data("benchmark.txt")).unwrap();
    let benchmark = Parameters::benchmark();
    // A byte order mark, `±` with and without spaces, a document end marker.
    let b = parse_yaml(&format!("\u{feff}{nested}"), None).unwrap();
    assert_eq!(b.parameters, benchmark);
    let b = parse_text(&format!("\u{feff}{text}"), None).unwrap();
    assert_eq!(b.parameters, benchmark);
    let b = parse_text(&text.replace("+/-", " ± "), None).unwrap();
    assert_eq!(
        b.uncertainties,
        parse_text(&text, None).unwrap().uncertainties
    );
    let b = parse_text(&text.replace("+/-", "±"), None).unwrap();
    assert_eq!(
        b.uncertainties,
        parse_text(&text, None).unwrap().uncertainties
    );
    let b = parse_yaml(&format!("{nested}...\n"), None).unwrap();
    assert_eq!(b.parameters, benchmark);
    let b = parse_yaml(&format!("---\n{nested}...\n"), None).unwrap();
    assert_eq!(b.parameters, benchmark);
    // Implied keys: read and checked.
    let flat = std::fs::read_to_string(data("benchmark-flat.yml")).unwrap();
    let ok = format!("{flat}IRzz: 0.0603\nIFzz: 0.1405\nyB: 0.0\nyH: 0\n");
    assert!(parse_yaml(&ok, None).unwrap().warnings.is_empty());
    let e = parse_yaml(&format!("{flat}IRzz: 0.09\n"), None).unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::Physical, Some("IRzz"))
    );
    assert!(
        e.rule.contains("must be equal to IRxx (0.0603), not 0.09"),
        "{e}"
    );
    let b = parse_yaml(&format!("{flat}IRzz: 0.061\n"), None).unwrap();
    assert!(
        b.warnings[0].message.contains("measurement noise"),
        "{:?}",
        b.warnings
    );
    let e = parse_yaml(&format!("{flat}yB: 0.1\n"), None).unwrap_err();
    assert_eq!(e.parameter.as_deref(), Some("yB"));
    // What is not BicycleParameters' format: errors.
    let e = parse_yaml(&format!("{nested}speed: 5\n"), None).unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::Unknown, Some("speed"))
    );
    assert!(e.rule.contains("outside `values:`"), "{e}");
    let e = parse_yaml(&format!("{nested}---\n{nested}"), None).unwrap_err();
    assert!(e.rule.contains("several"), "{e}");
    let e = parse_yaml(&flat.replace("g: 9.81", "g: 0"), None).unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::Physical, Some("g"))
    );
}

#[test]
fn bicycles_users_bring_at_the_edges_of_validity() {
    // A massless fork, no gyroscopic effect: valid.
    let mut p = Parameters::benchmark();
    p.m_h = 0.0;
    (p.i_hxx, p.i_hyy, p.i_hzz, p.i_hxz) = (0.0, 0.0, 0.0, 0.0);
    assert_eq!(Bicycle::from(p).validate(), Ok(vec![]));
    let mut p = Parameters::benchmark();
    (p.i_ryy, p.i_fyy) = (0.0, 0.0);
    assert_eq!(Bicycle::from(p).validate(), Ok(vec![]));
    // Nothing resists steering: a singular mass matrix.
    let mut p = Parameters::benchmark();
    (p.m_h, p.m_f, p.i_fxx, p.i_fyy) = (0.0, 0.0, 0.0, 0.0);
    (p.i_hxx, p.i_hyy, p.i_hzz, p.i_hxz) = (0.0, 0.0, 0.0, 0.0);
    let e = Bicycle::from(p).validate().unwrap_err();
    assert!(
        e.rule.contains("mass matrix M is not positive definite"),
        "{e}"
    );
}

#[test]
fn validate_names_fields_for_parameters_built_in_code() {
    assert!(Bicycle::benchmark().validate().is_ok());
    let mut p = Parameters::benchmark();
    p.i_bxz = f64::NAN;
    let e = Bicycle::from(p).validate().unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::NotFinite, Some("i_bxz"))
    );
    let mut p = Parameters::benchmark();
    p.lambda = -std::f64::consts::FRAC_PI_2;
    assert_eq!(
        Bicycle::from(p)
            .validate()
            .unwrap_err()
            .parameter
            .as_deref(),
        Some("lambda")
    );
}

#[test]
fn random_bicycles_pass_validation() {
    use whipple_tests::{RandomBicycles, Space};
    for p in RandomBicycles::new(Space::Extreme, 8).take(2000) {
        Bicycle::from(p)
            .validate()
            .unwrap_or_else(|e| panic!("{e}: {p:?}"));
    }
}

/// Hostile inputs, now that a full YAML parser reads the files: each is
/// refused quickly, with a message, instead of hanging or exhausting memory.
mod hostile {
    use std::time::{Duration, Instant};

    use super::*;

    fn refused_quickly(e: impl FnOnce() -> ParameterError) -> ParameterError {
        let start = Instant::now();
        let e = e();
        assert!(
            start.elapsed() < Duration::from_secs(2),
            "took {:?}",
            start.elapsed()
        );
        e
    }

    #[test]
    fn an_alias_bomb() {
        let mut text = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n");
        for i in 1..10 {
            let p = i - 1;
            text += &format!(
                "a{i}: &a{i} [*a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}]\n"
            );
        }
        let e = refused_quickly(|| parse_yaml(&text, None).unwrap_err());
        assert_eq!((e.kind, e.line), (ErrorKind::Syntax, Some(2)), "{e}");
        assert!(e.rule.contains("aliases"), "{e}");
    }

    #[test]
    fn deep_nesting() {
        // Flow style: the YAML scanner's own recursion limit refuses it.
        let text = "[".repeat(100_000) + &"]".repeat(100_000);
        let e = refused_quickly(|| parse_yaml(&text, None).unwrap_err());
        assert_eq!(e.kind, ErrorKind::Syntax);
        assert!(e.rule.contains("recursion limit"), "{e}");
        // Block style, within the scanner's limit: refused beyond eight levels.
        let text: String = (0..20).map(|i| format!("{}a:\n", "  ".repeat(i))).collect();
        let e = refused_quickly(|| parse_yaml(&text, None).unwrap_err());
        assert_eq!((e.kind, e.line), (ErrorKind::Syntax, Some(9)), "{e}");
        assert!(e.rule.contains("nested deeper than 8 levels"), "{e}");
    }

    #[test]
    fn a_huge_file_and_an_endless_line() {
        let dir = tempfile::tempdir().unwrap();
        let big = dir.path().join("big.txt");
        std::fs::write(&big, "w = 1.02 ".repeat(400_000)).unwrap();
        let e = refused_quickly(|| Bicycle::from_path(&big).unwrap_err());
        assert_eq!(e.kind, ErrorKind::Io);
        assert!(e.to_string().contains("not a parameter file"), "{e}");
    }

    #[test]
    fn devices_and_fifos() {
        let e = refused_quickly(|| Bicycle::from_path("/dev/zero").unwrap_err());
        assert!(e.to_string().contains("not a regular file"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("bike.yml");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let e = refused_quickly(|| Bicycle::from_path(&fifo).unwrap_err());
            assert!(e.to_string().contains("not a regular file"), "{e}");
        } else {
            assert!(std::env::var_os("CI").is_none(), "mkfifo is missing");
        }
    }

    #[test]
    fn binary_garbage() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("bike.txt");
        std::fs::write(&file, [0xff, 0xfe, 0x00, 0x41]).unwrap();
        let e = refused_quickly(|| Bicycle::from_path(&file).unwrap_err());
        assert!(e.to_string().contains("not UTF-8"), "{e}");
    }
}

/// The front frame measured as its parts: a file that gives some of G's
/// or S's quantities but not all is refused naming the first one missing;
/// bodies other than G and S are still refused as bodies the model lacks.
#[test]
fn front_frame_parts_must_be_whole() {
    let rigid =
        std::fs::read_to_string(data("bicycleparameters/repository/RigidBenchmark.txt")).unwrap();
    let without_zs: String = rigid
        .lines()
        .filter(|l| !l.starts_with("zS"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = parse_text(&without_zs, None).unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::Missing, Some("zS")),
        "{e}"
    );
    assert!(e.rule.contains("handlebar G and the fork S"), "{e}");
    let e = parse_text(&format!("{rigid}IDxx = 1.0\n"), None).unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::Unsupported, Some("IDxx")),
        "{e}"
    );
    let e = parse_text(&format!("{rigid}mG = 1.0\n"), None).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Duplicate, "{e}");
    // Moving S's mass centre breaks the combination: warned, H is used.
    let moved = rigid.replace("xS = 0.892294163528", "xS = 0.95");
    let b = parse_text(&moved, None).unwrap();
    let warned: Vec<_> = b
        .warnings
        .iter()
        .filter_map(|w| w.parameter.as_deref())
        .collect();
    assert!(
        warned.contains(&"xH") && warned.contains(&"IHzz"),
        "{warned:?}"
    );
    assert!(!warned.contains(&"mH"), "{warned:?}");
    assert_eq!(b.parameters.x_h, 0.818396445062);
}

/// Files written by whipple in either format read back as what was
/// written; a text that would not read back is never written.
#[test]
fn writing_files_reads_back_or_writes_nothing() {
    use whipple::files::{FileFormat, save, to_string};
    let b = Bicycle::from_path(data("bicycleparameters/repository/BrowserBenchmark.txt")).unwrap();
    for format in [FileFormat::Text, FileFormat::Yaml] {
        let text = to_string(&b, format);
        let back = match format {
            FileFormat::Text => parse_text(&text, None),
            _ => parse_yaml(&text, None),
        }
        .unwrap();
        assert_eq!(back.parameters, b.parameters, "{text}");
        if format == FileFormat::Text {
            assert_eq!(back.uncertainties, b.uncertainties);
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out.txt");
    let text = to_string(&b, FileFormat::Text);
    // Not what it claims to be: refused, nothing written.
    let mut other = b.parameters;
    other.c += 0.01;
    let e = save(&target, &text, FileFormat::Text, &other)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("would not read back") && e.contains("nothing written"),
        "{e}"
    );
    let e = save(&target, "w = oops\n", FileFormat::Text, &b.parameters)
        .unwrap_err()
        .to_string();
    assert!(e.contains("w: the value `oops` is not a number"), "{e}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    save(&target, &text, FileFormat::Text, &b.parameters).unwrap();
    assert_eq!(std::fs::read_to_string(&target).unwrap(), text);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

/// Errors that wrap another keep it as their source: the operating
/// system's error behind a file that cannot be read or written.
#[test]
fn errors_keep_their_sources() {
    use std::error::Error;
    use whipple::files::{FileFormat, SaveError, save, to_string};
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.txt");
    let e = Bicycle::from_path(&missing).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
    let io = e.source().and_then(|s| s.downcast_ref::<std::io::Error>());
    assert_eq!(
        io.map(std::io::Error::kind),
        Some(std::io::ErrorKind::NotFound)
    );
    // Errors of our own have none.
    assert!(error("w = 1\n").source().is_none());

    let b = Bicycle::benchmark();
    let text = to_string(&b, FileFormat::Text);
    let nowhere = dir.path().join("no such directory").join("out.txt");
    let e = save(&nowhere, &text, FileFormat::Text, &b.parameters).unwrap_err();
    assert!(matches!(e, SaveError::Write(_)), "{e}");
    let write = e.source().expect("the write error");
    assert!(write.to_string().contains("cannot write"), "{write}");
    assert!(
        write.source().is_some_and(|s| s.is::<std::io::Error>()),
        "{write}"
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
