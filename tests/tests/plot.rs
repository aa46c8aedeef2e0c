//! The figures for bicycles of every kind: axes that hold the data and
//! little more, tick labels at round numbers that never overprint, the
//! bicycle's name in every title, a grid, every decade of a Bode diagram
//! labelled, every double root marked, several bicycles in one Figure 3,
//! and PNGs of the SVGs.

use whipple::plot::{Bode, Drawing, Eigenvalues, Simulation, Tornado, png};
use whipple::report::Sensitivity;
use whipple::{Bicycle, Input, Output};
use whipple_tests::{RandomBicycles, Space, data};

fn figure(bicycle: &Bicycle, v_max: f64) -> Eigenvalues {
    Eigenvalues::new(&[bicycle], 0.0, v_max)
}

fn check(bicycle: &Bicycle, v_max: f64) {
    let figure = figure(bicycle, v_max);
    let ((v0, v1), (y0, y1)) = figure.axes();
    assert_eq!((v0, v1), (0.0, v_max));
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for point in &figure.loci[0].sweep {
        for z in point.eigenvalues {
            lo = lo.min(z.re);
            hi = hi.max(z.re).max(z.im);
        }
    }
    assert!(
        y0 <= lo && hi <= y1,
        "{lo}..{hi} not inside the axis {y0}..{y1}"
    );
    let span = (hi - lo).max(1.0);
    assert!(
        y1 - y0 <= 1.6 * span + 2.0,
        "the axis {y0}..{y1} is far wider than the data {lo}..{hi}"
    );
    let svg = figure.svg().expect("an SVG");
    assert!(svg.contains("forward speed v [m/s]"));
    ticks_are_round(&svg);
}

#[test]
fn axes_fit_the_data_of_any_bicycle() {
    check(&Bicycle::benchmark(), 10.0);
    check(&Bicycle::benchmark(), 50.0);
    let bicycles = RandomBicycles::new(Space::Typical, 77)
        .take(20)
        .chain(RandomBicycles::new(Space::Extreme, 78).take(20));
    for p in bicycles {
        check(&Bicycle::from(p), 10.0);
    }
}

#[test]
fn the_png_is_a_png_of_the_figure() {
    let svg = figure(&Bicycle::benchmark(), 10.0).svg().unwrap();
    let bytes = png(&svg).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    // Width and height from the IHDR chunk: the SVG's size.
    let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((width, height), (1720, 1000));
}

/// The `<text>` elements of an SVG: their x, y and content.
fn labels(svg: &str) -> Vec<(f64, f64, String)> {
    let attribute = |tag: &str, name: &str| -> f64 {
        let start = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        tag[start..].split('"').next().unwrap().parse().unwrap()
    };
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let (tag, rest) = t.split_once('>').unwrap();
            let text = rest.split("</text>").next().unwrap().trim().to_string();
            (attribute(tag, "x"), attribute(tag, "y"), text)
        })
        .collect()
}

/// The labels that are numbers: the tick labels.
fn numbers(svg: &str) -> Vec<(f64, f64, String)> {
    labels(svg)
        .into_iter()
        .filter(|(_, _, t)| t.parse::<f64>().is_ok())
        .collect()
}

/// Every tick label is a short round number (no `0.1500000000000001`),
/// and the labels of one axis (one row or one column) never repeat and
/// are evenly spaced in value.
fn ticks_are_round(svg: &str) {
    let ticks = numbers(svg);
    assert!(ticks.len() >= 6, "{ticks:?}");
    for (_, _, t) in &ticks {
        let digits = t.trim_start_matches('-').replace('.', "");
        let significant = digits
            .trim_start_matches('0')
            .split('e')
            .next()
            .unwrap()
            .len();
        assert!(significant <= 4, "tick label `{t}` is not a round number");
    }
    // Group by row (the same y) and by column (the same x); along each,
    // in order of position, no label repeats its neighbour, and the steps
    // between neighbours are equal within each monotonic run (a column
    // may hold two panels' axes, one above the other).
    for by_row in [true, false] {
        let mut groups: std::collections::BTreeMap<i64, Vec<(f64, f64)>> = Default::default();
        for (x, y, t) in &ticks {
            let (key, at) = if by_row { (*y, *x) } else { (*x, *y) };
            groups
                .entry(key as i64)
                .or_default()
                .push((at, t.parse().unwrap()));
        }
        for mut line in groups.into_values().filter(|v| v.len() >= 3) {
            line.sort_by(|a, b| a.0.total_cmp(&b.0));
            let values: Vec<f64> = line.iter().map(|p| p.1).collect();
            let steps: Vec<f64> = values.windows(2).map(|w| w[1] - w[0]).collect();
            assert!(
                steps.iter().all(|&d| d != 0.0),
                "repeated tick labels {values:?}"
            );
            for run in steps.chunk_by(|a, b| a.signum() == b.signum()) {
                let logarithmic = values.iter().all(|&v| v > 0.0)
                    && run
                        .iter()
                        .any(|&d| (d - run[0]).abs() > 1e-9 * run[0].abs());
                if !logarithmic {
                    assert!(
                        run.iter()
                            .all(|&d| (d - run[0]).abs() <= 1e-9 * run[0].abs()),
                        "uneven tick labels {values:?}"
                    );
                }
            }
        }
    }
}

/// Every v_d is marked, of both kinds; speed labels never overprint one
/// another, even where v_w and v_c lie close (BicycleParameters'
/// Browserins: 4.03 and 4.29); every mode drawn is in the legend; the
/// title names the bicycle; nothing non-finite reaches the SVG.
#[test]
fn speed_marks_and_legend() {
    for file in [
        "bicycleparameters/repository/BrowserinsBenchmark.txt",
        "bicycleparameters/repository/BrowserBenchmark.txt",
        "bicycleparameters/repository/PistaBenchmark.txt",
        "bicycleparameters/parameter-sets/benchmark-pistarideroptimized3ms.yml",
        "toy.yml",
        "benchmark.txt",
    ] {
        let bicycle = Bicycle::from_path(data(file)).unwrap();
        let v_max = 12.0;
        let figure = figure(&bicycle, v_max);
        let svg = figure.svg().unwrap();
        let all = labels(&svg);
        let name = bicycle.name.clone().unwrap();
        assert!(
            all.iter()
                .any(|(_, _, t)| t.contains(&name) && t.contains("Eigenvalues")),
            "{file}: no title naming {name}"
        );
        let speed_labels: Vec<_> = all
            .iter()
            .filter(|(_, _, t)| t.starts_with("v_") && t.contains(" = "))
            .collect();
        let roots = bicycle.double_roots();
        let marks = roots.iter().filter(|d| d.speed <= v_max).count()
            + [bicycle.weave_speed(), bicycle.capsize_speed()]
                .iter()
                .flatten()
                .filter(|&&v| v <= v_max)
                .count();
        assert_eq!(speed_labels.len(), marks, "{file}: {speed_labels:?}");
        for d in roots.iter().filter(|d| d.speed <= v_max) {
            let label = format!("v_d = {:.3}", d.speed);
            assert!(
                speed_labels.iter().any(|(_, _, t)| *t == label),
                "{file}: {label} ({:?}) not marked",
                d.kind
            );
        }
        for (i, a) in speed_labels.iter().enumerate() {
            for b in &speed_labels[i + 1..] {
                // 13 pt at 2×: a label is about 2 × 13 × 0.6 × 12 characters wide.
                let apart = (a.0 - b.0).abs() > 200.0 || (a.1 - b.1).abs() >= 26.0;
                assert!(apart, "{file}: {a:?} overprints {b:?}");
            }
        }
        for mode in figure.loci[0].sweep.iter().flat_map(|p| p.modes) {
            assert!(
                all.iter().any(|(_, _, t)| *t == mode.to_string()),
                "{file}: {mode} drawn but not in the legend"
            );
        }
        assert!(
            svg.contains("<line") || svg.contains("<polyline"),
            "{file}: no grid"
        );
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{file}");
        ticks_are_round(&svg);
    }
    // Browser's pair that splits near 1.96 m/s: marked as a split.
    let browser = Bicycle::from_path(data("bicycleparameters/repository/BrowserBenchmark.txt"));
    let svg = figure(&browser.unwrap(), 10.0).svg().unwrap();
    assert!(
        labels(&svg)
            .iter()
            .any(|(_, _, t)| t == "v_d: a pair splits")
    );
    assert!(labels(&svg).iter().any(|(_, _, t)| t == "v_d = 1.962"));
    // Huge speeds: finite coordinates throughout.
    let svg = figure(&Bicycle::benchmark(), 1e200).svg().unwrap();
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
}

/// `--ylim`: the paper's −10..10 1/s, ticks at round numbers, nothing
/// drawn outside it.
#[test]
fn a_fixed_eigenvalue_axis() {
    let figure = figure(&Bicycle::benchmark(), 10.0).with_ylim(-10.0, 10.0);
    assert_eq!(figure.axes().1, (-10.0, 10.0));
    let svg = figure.svg().unwrap();
    let left: Vec<String> = {
        let ticks = numbers(&svg);
        let x0 = ticks.iter().map(|t| t.0).fold(f64::INFINITY, f64::min);
        ticks
            .into_iter()
            .filter(|t| t.0 == x0)
            .map(|t| t.2)
            .collect()
    };
    assert!(
        left.contains(&"-10".to_string()) && left.contains(&"10".to_string()),
        "{left:?}"
    );
    ticks_are_round(&svg);
}

/// Several bicycles in one Figure 3: a legend row and marks for each.
#[test]
fn several_bicycles_in_one_figure() {
    let a = Bicycle::benchmark();
    let b = Bicycle::from_path(data("bicycleparameters/repository/BrowserBenchmark.txt")).unwrap();
    let c = Bicycle::from_path(data("bicycleparameters/repository/PistaBenchmark.txt")).unwrap();
    let figure = Eigenvalues::new(&[&a, &b, &c], 0.0, 10.0);
    let svg = figure.svg().unwrap();
    let all = labels(&svg);
    for name in ["benchmark", "BrowserBenchmark", "PistaBenchmark"] {
        assert!(
            all.iter().any(|(_, _, t)| t == name),
            "{name} not in the legend"
        );
        assert!(
            all.iter()
                .any(|(_, _, t)| t.starts_with("Eigenvalues") && t.contains(name))
        );
    }
    let weave_marks = all
        .iter()
        .filter(|(_, _, t)| t.starts_with("v_w = "))
        .count();
    assert_eq!(weave_marks, 3);
    ticks_are_round(&svg);
}

/// The tornado chart of Browser: its tick labels were raw floats that
/// overprinted (`-0.049999999999999996`).
#[test]
fn tornado_ticks_are_round_numbers() {
    let bike =
        Bicycle::from_path(data("bicycleparameters/repository/BrowserBenchmark.txt")).unwrap();
    let report = Sensitivity::new(&bike, None);
    let tornado = Tornado {
        title: format!("{}: +1 % effects", report.subject.bicycle),
        rows: report
            .effects
            .iter()
            .filter(|e| e.largest() > 0.0)
            .map(|e| {
                (
                    e.parameter.to_string(),
                    e.weave_speed_change,
                    e.capsize_speed_change,
                )
            })
            .collect(),
    };
    let svg = tornado.svg().unwrap();
    ticks_are_round(&svg);
    // The rows are named as the user's file names them.
    assert!(
        labels(&svg)
            .iter()
            .any(|(_, _, t)| t == "IHxz" || t == "lam")
    );
}

/// Every decade of a Bode diagram's frequency axis is labelled.
#[test]
fn bode_labels_every_decade() {
    let bike = Bicycle::benchmark();
    let omegas: Vec<f64> = (0..=300)
        .map(|k| 0.01 * 10f64.powf(k as f64 / 75.0))
        .collect();
    let bode = Bode {
        title: "benchmark: steer torque → lean angle".into(),
        curves: [2.0, 5.0]
            .iter()
            .map(|&v| {
                (
                    v,
                    bike.frequency_response(Input::Steer, Output::Lean, v, &omegas),
                )
            })
            .collect(),
    };
    let svg = bode.svg().unwrap();
    let ticks: Vec<String> = numbers(&svg).into_iter().map(|t| t.2).collect();
    for decade in ["0.01", "0.1", "1", "10", "100"] {
        let n = ticks.iter().filter(|t| *t == decade).count();
        assert!(
            n >= 2,
            "decade {decade} labelled {n} times, not once per panel: {ticks:?}"
        );
    }
    ticks_are_round(&svg);
}

/// Figure 4's axes: round ticks on both y axes and the bicycle named.
#[test]
fn figure_4_ticks_and_title() {
    let bike = Bicycle::benchmark();
    let start = whipple::nonlinear::State {
        phi_dot: 0.5,
        ..bike.upright(4.6)
    };
    let run = bike
        .simulate(start, [0.0; 3], 5.0, &Default::default())
        .unwrap();
    let svg = Simulation::of("benchmark: Figure 4".into(), &run)
        .svg()
        .unwrap();
    ticks_are_round(&svg);
    assert!(
        labels(&svg)
            .iter()
            .any(|(_, _, t)| t == "benchmark: Figure 4")
    );
}

/// The leaning rider's Figure 3 ([`whipple::plot::Locus::of_model`]): six
/// root branches, each a continuous curve through that speed's
/// eigenvalues, the ends of the stable range marked, and the axis holding
/// every real part and positive imaginary part.
#[test]
fn the_leaning_riders_figure_3_follows_its_eigenvalues() {
    use whipple::plot::{Colouring, Locus};
    let path = data("mooreriderlean2012-browserjason.yml");
    let file = whipple::files::read_rider_lean(&path, whipple::Validation::Strict).unwrap();
    let model = whipple::LinearModel::from(&file.model);
    let locus = Locus::of_model("Browser + Jason, leaning", &model, 0.0, 10.0).unwrap();
    let branches: std::collections::BTreeSet<usize> = locus
        .curves
        .iter()
        .map(|c| match c.colouring {
            Colouring::Branch(b) => b,
            Colouring::Mode(m) => panic!("a named mode {m} for a model of order 3"),
        })
        .collect();
    assert_eq!(branches.len(), 6);
    // Every point of a real-part curve is the real part of an eigenvalue
    // at its speed, and the six at a speed are all drawn.
    let at = |v: f64| -> Vec<f64> {
        let mut re: Vec<f64> = locus
            .curves
            .iter()
            .filter(|c| !c.imaginary)
            .flat_map(|c| c.points.iter().filter(|p| p.0 == v).map(|p| p.1))
            .collect();
        re.sort_by(f64::total_cmp);
        re
    };
    for k in [0, 100, 400, 800] {
        let v = 10.0 * k as f64 / 800.0;
        let mut want: Vec<f64> = model.eigenvalues(v).unwrap().iter().map(|z| z.re).collect();
        want.sort_by(f64::total_cmp);
        assert_eq!(at(v), want, "at {v}");
    }
    // Branches are continuous: no jump between neighbouring speeds larger
    // than the eigenvalues move.
    for c in &locus.curves {
        for w in c.points.windows(2) {
            assert!((w[1].1 - w[0].1).abs() < 1.5, "a jump at {}: {w:?}", w[0].0);
        }
    }
    let figure = Eigenvalues::of(vec![locus]);
    let svg = figure.svg().unwrap();
    assert!(svg.contains("v = 4.806") && svg.contains("v = 6.893"));
    let (_, (y0, y1)) = figure.axes();
    assert!(y0 <= -24.0 && y1 >= 7.0, "{y0}..{y1}");
}
