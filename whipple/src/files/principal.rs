//! Files in Moore's principal parameterization (BicycleParameters'
//! `Moore2019ParameterSet`, `parameterization: principal`): read, checked,
//! and converted to the benchmark parameters by the derived closed form
//! ([`Principal::to_benchmark`]), their uncertainties carried through its
//! Jacobian.

use super::{Entry, ErrorKind, Errors, ParameterError, ParameterWarning, Validation};
use crate::tolerances::{MEASUREMENT_NOISE_RELATIVE, VALIDATION_RELATIVE};
use crate::{Bicycle, ByParameter, Parameters, Principal};

/// A bicycle read in the principal parameterization: the values and the
/// standard uncertainty of each (`None` where the source gives none), in
/// the order of [`Principal::FIELDS`]. The benchmark parameters are
/// [`Principal::to_benchmark`] of these; their uncertainties are
/// correlated (one k_Daa moves I_Bxx, I_Bzz and I_Bxz), so the analysis
/// propagates the principal ones.
#[derive(Debug, Clone, PartialEq)]
pub struct PrincipalSource {
    pub parameters: Principal,
    pub uncertainties: [Option<f64>; 33],
}

impl PrincipalSource {
    /// The standard uncertainty of each benchmark parameter, to first
    /// order (each alone: they are correlated).
    pub fn benchmark_uncertainties(&self) -> ByParameter<Option<f64>> {
        if self.uncertainties.iter().all(Option::is_none) {
            return ByParameter([None; 26]);
        }
        let j = self.parameters.to_benchmark_jacobian();
        ByParameter(std::array::from_fn(|i| {
            let var: f64 = j[i]
                .iter()
                .zip(&self.uncertainties)
                .map(|(d, s)| (d * s.unwrap_or(0.0)).powi(2))
                .sum();
            Some(var.sqrt())
        }))
    }

    /// √Σ_k (σ_k Σ_i g_i ∂b_i/∂p_k)²: the first-order standard uncertainty
    /// of a quantity whose gradient in the benchmark parameters is `g`.
    pub fn propagate(&self, g: &[f64; 26]) -> f64 {
        let j = self.parameters.to_benchmark_jacobian();
        (0..33)
            .map(|k| {
                let dk: f64 = (0..26).map(|i| g[i] * j[i][k]).sum();
                (dk * self.uncertainties[k].unwrap_or(0.0)).powi(2)
            })
            .sum::<f64>()
            .sqrt()
    }
}

/// What an implied key must equal: another key times a sign, or 0.
type Equal = Option<(&'static str, f64)>;

/// Keys BicycleParameters' principal sets carry that the 33 imply, each
/// with what it must equal and why.
const IMPLIED: [(&str, Equal, &str); 13] = [
    (
        "kRbb",
        Some(("kRaa", 1.0)),
        "the rear wheel is symmetric about its axle",
    ),
    (
        "kFbb",
        Some(("kFaa", 1.0)),
        "the front wheel is symmetric about its axle",
    ),
    (
        "xR",
        None,
        "the rear wheel centre is above the origin, the rear contact",
    ),
    (
        "zR",
        Some(("rR", -1.0)),
        "the rear wheel centre is one radius above the ground",
    ),
    (
        "xF",
        Some(("w", 1.0)),
        "the front wheel centre is one wheelbase ahead",
    ),
    (
        "zF",
        Some(("rF", -1.0)),
        "the front wheel centre is one radius above the ground",
    ),
    ("yR", None, "the bicycle is symmetric about the x–z plane"),
    ("yF", None, "the bicycle is symmetric about the x–z plane"),
    ("yD", None, "the bicycle is symmetric about the x–z plane"),
    ("yP", None, "the bicycle is symmetric about the x–z plane"),
    ("yH", None, "the bicycle is symmetric about the x–z plane"),
    (
        "alphaR",
        None,
        "a wheel's principal axes are any in its plane",
    ),
    (
        "alphaF",
        None,
        "a wheel's principal axes are any in its plane",
    ),
];

/// Keys of the rider's drawn size (BicycleParameters' plots): read, not
/// used by the dynamics.
const DRAWN: [&str; 2] = ["lP", "wP"];

/// Whether `entries` are in the principal parameterization: a name only
/// it has (a radius of gyration, an angle α, the rider's mass).
pub(super) fn is_principal(entries: &[Entry]) -> bool {
    entries.iter().any(|e| {
        Principal::BICYCLE_PARAMETERS_NAMES.contains(&e.name.as_str())
            && !Parameters::BICYCLE_PARAMETERS_NAMES.contains(&e.name.as_str())
    })
}

/// The bicycle of a principal parameter set.
pub(super) fn assemble(entries: Vec<Entry>, err: &Errors) -> Result<Bicycle, ParameterError> {
    let names = Principal::BICYCLE_PARAMETERS_NAMES;
    let mut found: [Option<Entry>; 33] = std::array::from_fn(|_| None);
    let mut implied: [Option<Entry>; IMPLIED.len()] = Default::default();
    let mut speed: Option<Entry> = None;
    let mut drawn: [Option<Entry>; 2] = Default::default();
    for e in entries {
        let slot = if e.name == "v" {
            &mut speed
        } else if let Some(i) = names.iter().position(|&n| n == e.name) {
            &mut found[i]
        } else if let Some(i) = IMPLIED.iter().position(|(n, ..)| *n == e.name) {
            &mut implied[i]
        } else if let Some(i) = DRAWN.iter().position(|&n| n == e.name) {
            &mut drawn[i]
        } else {
            let rule = format!(
                "not a parameter of the principal parameterization (Moore 2019); expected one of {} \
                 (or v, {}, {})",
                names.join(" "),
                DRAWN.join(" "),
                IMPLIED.map(|(n, ..)| n).join(" ")
            );
            return Err(err.at(ErrorKind::Unknown, e.line, Some(&e.name), &rule));
        };
        if let Some(first) = slot {
            let rule = format!("given twice (first on line {})", first.line);
            return Err(err.at(ErrorKind::Duplicate, e.line, Some(&e.name), &rule));
        }
        *slot = Some(e);
    }
    let mut values = [0.0; 33];
    let mut uncertainties = [None; 33];
    let mut lines = [0usize; 33];
    let given = found.iter().flatten().count();
    for (i, slot) in found.iter().enumerate() {
        let Some(e) = slot else {
            return Err(ParameterError {
                kind: ErrorKind::Missing,
                file: err.file.map(Path::to_path_buf),
                line: None,
                parameter: Some(names[i].to_string()),
                rule: format!(
                    "missing (the file gives {given} of the 33 principal parameters of Moore 2019)"
                ),
                cause: None,
            });
        };
        (values[i], uncertainties[i], lines[i]) = (e.value, e.uncertainty, e.line);
    }
    let principal = Principal::from_array(values);
    let mut warnings = principal_rules(&principal, &lines, err)?;
    warnings.extend(implied_keys(&implied, &values, err)?);
    let parameters = principal.to_benchmark();
    // The benchmark rules on the converted parameters: an error names the
    // benchmark parameter, and says where it came from.
    let origin = " (in the benchmark parameters converted from the principal ones)";
    warnings.extend(err.converted(&parameters, origin, origin)?);
    let source = PrincipalSource {
        parameters: principal,
        uncertainties,
    };
    Ok(Bicycle {
        uncertainties: source.benchmark_uncertainties(),
        speed: speed.as_ref().map(|e| e.value),
        speed_uncertainty: speed.and_then(|e| e.uncertainty),
        warnings,
        principal: Some(source),
        ..Bicycle::from(parameters)
    })
}

use std::path::Path;

/// The principal parameters' own rules: masses and radii of gyration not
/// negative, each body's principal moments m k² within the triangle
/// inequality. The converted benchmark parameters are then checked by
/// the benchmark rules.
fn principal_rules(
    p: &Principal,
    lines: &[usize; 33],
    err: &Errors,
) -> Result<Vec<ParameterWarning>, ParameterError> {
    let names = Principal::BICYCLE_PARAMETERS_NAMES;
    let values = p.to_array();
    let mut warnings = Vec::new();
    for (i, name) in names.iter().enumerate() {
        let v = values[i];
        let rule = if (name.starts_with('m') || name.starts_with('k')) && v < 0.0 {
            let what = if name.starts_with('m') {
                "a mass"
            } else {
                "a radius of gyration"
            };
            format!("{what} must not be negative, not {v}")
        } else {
            continue;
        };
        let e = err.at(ErrorKind::Physical, lines[i], Some(name), &rule);
        if err.validation == Validation::WarnOnly {
            warnings.push(e.into());
        } else {
            return Err(e);
        }
    }
    // A rigid body's principal moments obey the triangle inequality: each
    // k² at most the sum of the other two (within measurement noise, a
    // warning).
    for body in ["D", "P", "H"] {
        let k = ["aa", "yy", "bb"].map(|a| {
            let name = format!("k{body}{a}");
            let i = names.iter().position(|n| *n == name).expect("a parameter");
            (names[i], values[i] * values[i], lines[i])
        });
        for (n, &(name, k2, line)) in k.iter().enumerate() {
            let others: f64 = k
                .iter()
                .enumerate()
                .filter(|(m, _)| *m != n)
                .map(|(_, x)| x.1)
                .sum();
            if k2 <= others * (1.0 + VALIDATION_RELATIVE) {
                continue;
            }
            let excess = (k2 - others) / others;
            let within_noise = excess <= MEASUREMENT_NOISE_RELATIVE;
            let mut rule = format!(
                "the principal moments of {body} break the triangle inequality by {:.2} %: \
                 {name}² = {k2} > {others}, the sum of the other two squared radii of gyration",
                100.0 * excess
            );
            if within_noise && err.validation == Validation::Strict {
                rule += &format!(
                    "; accepted as measurement noise (at most {} %)",
                    MEASUREMENT_NOISE_RELATIVE * 100.0
                );
            }
            let e = err.at(ErrorKind::Physical, line, Some(name), &rule);
            if within_noise || err.validation == Validation::WarnOnly {
                warnings.push(e.into());
            } else {
                return Err(e);
            }
        }
    }
    Ok(warnings)
}

/// The implied keys against what they must be.
fn implied_keys(
    implied: &[Option<Entry>; IMPLIED.len()],
    values: &[f64; 33],
    err: &Errors,
) -> Result<Vec<ParameterWarning>, ParameterError> {
    let names = Principal::BICYCLE_PARAMETERS_NAMES;
    let mut warnings = Vec::new();
    for ((name, equal_to, why), e) in IMPLIED.iter().zip(implied) {
        let Some(e) = e else { continue };
        let (expected, what) = match equal_to {
            Some((other, sign)) => {
                let i = names.iter().position(|n| n == other).expect("a parameter");
                let x = sign * values[i];
                let signed = if *sign < 0.0 { "−" } else { "" };
                (x, format!("{signed}{other} ({x})"))
            }
            None => (0.0, "0".to_string()),
        };
        warnings.extend(super::implied_key(e, name, expected, &what, why, err)?);
    }
    Ok(warnings)
}
