//! How the library's results are written as JSON (serde): complex numbers
//! as `[re, im]` pairs, a value per parameter as an object keyed by
//! BicycleParameters' names in the order of Table 1, and an infinite
//! speed (a range that never ends) as `null`.

use serde::Serializer;
use serde::ser::{SerializeMap, SerializeSeq};

use crate::{ByParameter, Complex64, Parameter, Parameters};

/// `x`, or `null` where it is not finite.
pub(crate) fn finite_or_null<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() {
        s.serialize_f64(*x)
    } else {
        s.serialize_none()
    }
}

/// An error as its message, or `null`.
pub(crate) fn display_option<T: std::fmt::Display, S: Serializer>(
    x: &Option<T>,
    s: S,
) -> Result<S::Ok, S::Error> {
    match x {
        Some(x) => s.collect_str(x),
        None => s.serialize_none(),
    }
}

/// Complex numbers as `[re, im]` pairs.
pub(crate) fn complex_pairs<S: Serializer>(z: &[Complex64], s: S) -> Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(z.len()))?;
    for z in z {
        seq.serialize_element(&[z.re, z.im])?;
    }
    seq.end()
}

/// The parameters as `{"w": 1.02, "c": 0.08, "lam": …}`.
pub(crate) fn parameters<S: Serializer>(p: &Parameters, s: S) -> Result<S::Ok, S::Error> {
    by_parameter(&ByParameter::from(*p), s)
}

/// A value per parameter as an object in BicycleParameters' names.
pub(crate) fn by_parameter<T: serde::Serialize, S: Serializer>(
    values: &ByParameter<T>,
    s: S,
) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(Parameter::ALL.len()))?;
    for (p, v) in values.iter() {
        map.serialize_entry(p.file_name(), v)?;
    }
    map.end()
}

/// A parameter by BicycleParameters' name: `"IBxx"`.
pub(crate) fn parameter<S: Serializer>(p: &Parameter, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(p.file_name())
}

/// A nonlinear state as its named fields: `{"x_p": …, …, "theta_r_dot": …}`.
pub(crate) mod state {
    use serde::Serializer;
    use serde::ser::SerializeMap;

    use crate::nonlinear::State;

    pub(crate) fn serialize<S: Serializer>(state: &State, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(State::FIELDS.len()))?;
        for (name, value) in State::FIELDS.iter().zip(state.to_array()) {
            map.serialize_entry(name, &value)?;
        }
        map.end()
    }
}

/// A leaning rider's state as a map of its fields.
pub(crate) mod rider_state {
    use serde::Serializer;
    use serde::ser::SerializeMap;

    use crate::nonlinear::RiderLeanState;

    pub(crate) fn serialize<S: Serializer>(
        state: &RiderLeanState,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(RiderLeanState::FIELDS.len()))?;
        for (name, value) in RiderLeanState::FIELDS.iter().zip(state.to_array()) {
            map.serialize_entry(name, &value)?;
        }
        map.end()
    }
}
