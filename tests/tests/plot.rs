//! Figure 3 for bicycles of every kind: the axes hold all of the data and
//! little more, and the figure renders.

use whipple::Bicycle;
use whipple::plot::{Figure, png};
use whipple_tests::{RandomBicycles, Space, data};

fn check(bicycle: &Bicycle, v_max: f64) {
    let figure = Figure::new(bicycle, 0.0, v_max);
    let ((v0, v1), (y0, y1)) = figure.axes();
    assert_eq!((v0, v1), (0.0, v_max));
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for point in &figure.sweep {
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
    let figure = Figure::new(&Bicycle::benchmark(), 0.0, 10.0);
    let bytes = png(&figure.svg().unwrap()).unwrap();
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

/// v_d is marked; speed labels never overprint one another, even where
/// v_w and v_c lie close (BicycleParameters' Browserins: 4.03 and 4.29);
/// every mode drawn is in the legend; nothing non-finite reaches the SVG.
#[test]
fn speed_marks_and_legend() {
    for (file, marks) in [
        ("bicycleparameters/BrowserinsBenchmark.txt", 4),
        ("bicycleparameters/PistaBenchmark.txt", 4),
        ("toy.yml", 3),
        ("benchmark.txt", 3),
    ] {
        let bicycle = Bicycle::from_path(data(file)).unwrap();
        let figure = Figure::new(&bicycle, 0.0, 10.0);
        let svg = figure.svg().unwrap();
        let speed_labels: Vec<_> = labels(&svg)
            .into_iter()
            .filter(|(_, _, t)| t.starts_with("v_"))
            .collect();
        assert_eq!(speed_labels.len(), marks, "{file}: {speed_labels:?}");
        assert!(
            speed_labels.iter().any(|(_, _, t)| t.starts_with("v_d = ")),
            "{file}"
        );
        for (i, a) in speed_labels.iter().enumerate() {
            for b in &speed_labels[i + 1..] {
                // 13 pt at 2×: a label is about 2 × 13 × 0.6 × 12 characters wide.
                let apart = (a.0 - b.0).abs() > 200.0 || (a.1 - b.1).abs() >= 26.0;
                assert!(apart, "{file}: {a:?} overprints {b:?}");
            }
        }
        for mode in figure.sweep.iter().flat_map(|p| p.modes) {
            assert!(
                labels(&svg).iter().any(|(_, _, t)| t == mode.name()),
                "{file}: {} drawn but not in the legend",
                mode.name()
            );
        }
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{file}");
    }
    // Huge speeds: finite coordinates throughout.
    let svg = Figure::new(&Bicycle::benchmark(), 0.0, 1e200)
        .svg()
        .unwrap();
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
}
