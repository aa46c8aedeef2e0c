//! Front frames given as their parts: the handlebar G and the fork S.

use std::path::Path;

use super::{Entry, ErrorKind, Errors, ParameterError, ParameterWarning};
use crate::Parameters;

/// The body a name like `IGxx`, `mS` or `zG` belongs to, if it names one
/// the Whipple model does not have (its bodies are R, B, H and F), and
/// which of the body's quantities it is (`xx`, `m`, `z`).
pub(super) fn extra_body(name: &str) -> Option<(char, &str)> {
    let mut chars = name.chars();
    let (body, quantity) = match chars.next()? {
        'I' => {
            let body = chars.next()?;
            let axes = chars.as_str();
            ["xx", "yy", "zz", "xy", "xz", "yz"]
                .contains(&axes)
                .then_some((body, axes))?
        }
        'm' | 'x' | 'y' | 'z' => {
            let body = chars.next()?;
            chars.next().is_none().then_some((body, &name[..1]))?
        }
        _ => return None,
    };
    (body.is_ascii_uppercase() && !"RBHF".contains(body)).then_some((body, quantity))
}

/// The bodies a front frame H may be measured as apart: BicycleParameters
/// measures the handlebar G and the fork S separately when the fork is
/// split, and its benchmark parameters give H as their combination.
pub(super) const FRONT_PARTS: [char; 2] = ['G', 'S'];

/// The quantities of each of [`FRONT_PARTS`], as the benchmark files give
/// them, and the front frame's parameter each is compared with.
pub(super) const PART_QUANTITIES: [(&str, &str); 7] = [
    ("m", "mH"),
    ("x", "xH"),
    ("z", "zH"),
    ("xx", "IHxx"),
    ("yy", "IHyy"),
    ("zz", "IHzz"),
    ("xz", "IHxz"),
];

/// How far the combination of G and S may differ from H (relative to the
/// size of the quantity) before it is a warning: the files print 12
/// digits.
const PARTS_AGREE_RELATIVE: f64 = 1e-9;

/// `x` with at most 7 significant digits, trailing zeros dropped.
fn significant(x: f64) -> String {
    let text = format!("{:.6e}", x);
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let value: f64 = format!("{mantissa}e{exponent}").parse().unwrap_or(x);
    format!("{value}")
}

/// One rigid body in the x–z plane: mass, mass centre and inertia tensor
/// (I_xx, I_yy, I_zz, I_xz) about it.
#[derive(Clone, Copy)]
pub(super) struct Body {
    m: f64,
    x: f64,
    z: f64,
    inertia: [f64; 4],
}

impl Body {
    /// The two bodies as one: the mass centre of both, and each inertia
    /// moved to it by the parallel-axis theorem,
    /// I_ij += m (|d|² δ_ij − d_i d_j).
    fn combined(a: Body, b: Body) -> Body {
        let m = a.m + b.m;
        let (x, z) = if m > 0.0 {
            ((a.m * a.x + b.m * b.x) / m, (a.m * a.z + b.m * b.z) / m)
        } else {
            (0.5 * (a.x + b.x), 0.5 * (a.z + b.z))
        };
        let mut inertia = [0.0; 4];
        for body in [a, b] {
            let (dx, dz) = (body.x - x, body.z - z);
            let moved = [
                body.inertia[0] + body.m * dz * dz,
                body.inertia[1] + body.m * (dx * dx + dz * dz),
                body.inertia[2] + body.m * dx * dx,
                body.inertia[3] - body.m * dx * dz,
            ];
            for (total, part) in inertia.iter_mut().zip(moved) {
                *total += part;
            }
        }
        Body { m, x, z, inertia }
    }

    fn values(&self) -> [f64; 7] {
        let [xx, yy, zz, xz] = self.inertia;
        [self.m, self.x, self.z, xx, yy, zz, xz]
    }
}

/// The front frame's parts G and S, read from the entries of `parts`, as
/// one body: an error names the first quantity missing.
pub(super) fn front_parts(parts: &[Entry], err: &Errors) -> Result<Option<Body>, ParameterError> {
    if parts.is_empty() {
        return Ok(None);
    }
    let mut bodies = Vec::new();
    for body in FRONT_PARTS {
        let mut values = [0.0; 7];
        for (k, (quantity, _)) in PART_QUANTITIES.iter().enumerate() {
            let name = match quantity.len() {
                1 => format!("{quantity}{body}"),
                _ => format!("I{body}{quantity}"),
            };
            let Some(e) = parts.iter().find(|e| e.name == name) else {
                let rule = format!(
                    "missing: the file measures the front frame as the handlebar G and the \
                     fork S apart, and gives {} but not {name}",
                    parts[0].name
                );
                return Err(ParameterError {
                    kind: ErrorKind::Missing,
                    file: err.file.map(Path::to_path_buf),
                    line: None,
                    parameter: Some(name),
                    rule,
                    cause: None,
                });
            };
            values[k] = e.value;
        }
        let [m, x, z, xx, yy, zz, xz] = values;
        bodies.push(Body {
            m,
            x,
            z,
            inertia: [xx, yy, zz, xz],
        });
    }
    Ok(Some(Body::combined(bodies[0], bodies[1])))
}

/// Where the front frame H differs from its parts G and S combined: one
/// warning per quantity, with the margin; H is what the model uses.
pub(super) fn compare_front(
    combined: &Body,
    values: &[f64; 26],
    lines: &[usize; 26],
    err: &Errors,
) -> Vec<ParameterWarning> {
    let names = Parameters::BICYCLE_PARAMETERS_NAMES;
    let given: [f64; 7] = PART_QUANTITIES
        .map(|(_, h)| values[names.iter().position(|n| *n == h).expect("a parameter")]);
    let scale = |k: usize| match k {
        0 => combined.m.abs(),
        1 | 2 => combined.x.abs().max(combined.z.abs()),
        _ => combined.inertia.iter().fold(0.0f64, |m, i| m.max(i.abs())),
    };
    let mut out = Vec::new();
    for (k, (quantity, h)) in PART_QUANTITIES.iter().enumerate() {
        let (want, got) = (combined.values()[k], given[k]);
        if (want - got).abs() <= PARTS_AGREE_RELATIVE * scale(k).max(f64::MIN_POSITIVE) {
            continue;
        }
        let what = match *quantity {
            "m" => "m_G + m_S".to_string(),
            "x" | "z" => format!("their mass centre's {quantity}"),
            axes => format!("their I_{axes} about H's mass centre (parallel axes)"),
        };
        let i = names.iter().position(|n| n == h).expect("a parameter");
        let margin = 100.0 * (got - want).abs() / got.abs().max(f64::MIN_POSITIVE);
        out.push(ParameterWarning {
            file: err.file.map(Path::to_path_buf),
            line: Some(lines[i]).filter(|&l| l > 0),
            parameter: Some(h.to_string()),
            message: format!(
                "H should be the handlebar G and the fork S combined, but {what} is {}, \
                 not {h} = {got} ({margin:.2} % apart); {h} is used",
                significant(want)
            ),
        });
    }
    out
}
