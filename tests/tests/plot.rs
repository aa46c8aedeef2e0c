//! Figure 3 for bicycles of every kind: the axes hold all of the data and
//! little more, and the figure renders.

use whipple::Bicycle;
use whipple::plot::{Figure, png};
use whipple_tests::{RandomBicycles, Space};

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
