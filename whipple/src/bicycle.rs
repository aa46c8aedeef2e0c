//! The bicycle the analysis works on: a parameter set, the standard
//! uncertainties a measurement file gives, and where it came from.

use std::path::{Path, PathBuf};

use crate::files::{self, ParameterError, ParameterWarning, PrincipalSource, Validation};
use crate::{ByParameter, Canonical, Gains, Parameters};

/// A bicycle: the 26 benchmark parameters (Table 1 of Meijaard et al.
/// 2007), optionally the standard uncertainty of each and a forward speed,
/// and a name.
///
/// Build one from a parameter file ([`Bicycle::from_path`]), from
/// [`Bicycle::benchmark`], or from any [`Parameters`] with `From` (which
/// does not check them; call [`Bicycle::validate`]). The stability
/// analysis is in [`crate::stability`].
#[derive(Debug, Clone, PartialEq)]
pub struct Bicycle {
    pub parameters: Parameters,
    /// The standard uncertainty of each parameter; `None` where the
    /// source gives none.
    pub uncertainties: ByParameter<Option<f64>>,
    /// The forward speed `v` the source names, if any.
    pub speed: Option<f64>,
    /// The standard uncertainty of [`Bicycle::speed`], if given.
    pub speed_uncertainty: Option<f64>,
    /// A short name: the file's stem, or `benchmark`.
    pub name: Option<String>,
    /// The file the parameters were read from.
    pub source: Option<PathBuf>,
    /// State feedback gains the source gives (BicycleParameters'
    /// `kTphi_phi` … `kTdel_deld`): see [`Bicycle::closed_loop`].
    pub gains: Option<Gains>,
    /// The principal parameters the source gave, if it was in Moore's
    /// principal parameterization: [`Bicycle::parameters`] are their
    /// conversion, and uncertainties propagate from these.
    pub principal: Option<PrincipalSource>,
    /// What reading the file found but did not refuse: rules broken within
    /// measurement noise, or every broken rule under
    /// [`Validation::WarnOnly`]. Show them to the user.
    pub warnings: Vec<ParameterWarning>,
}

impl Bicycle {
    /// The benchmark bicycle of Table 1, exact values, no uncertainties.
    pub fn benchmark() -> Self {
        Bicycle {
            name: Some("benchmark".into()),
            ..Parameters::benchmark().into()
        }
    }

    /// Reads and validates a parameter file: BicycleParameters' text format
    /// (`IBxx = 9.2+/-0.1`) or its YAML sets, flat or nested (see
    /// [`crate::files`]). Every error names the file, the line where there
    /// is one, the parameter and the rule it broke.
    /// Rules broken within measurement noise are kept in
    /// [`Bicycle::warnings`].
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self, ParameterError> {
        files::read(path.as_ref(), Validation::Strict)
    }

    /// [`Bicycle::from_path`] with the physical rules applied as
    /// `validation` says: [`Validation::WarnOnly`] turns every broken rule
    /// into a warning (the command's `--no-validate`).
    pub fn from_path_with(
        path: impl AsRef<Path>,
        validation: Validation,
    ) -> Result<Self, ParameterError> {
        files::read(path.as_ref(), validation)
    }

    /// Checks the physical rules of a standing bicycle: finite
    /// values, positive wheelbase, gravity and wheel radii, masses not
    /// negative with some mass in all, |λ| < π/2, frame inertia tensors
    /// positive semidefinite with principal moments that obey the triangle
    /// inequality, wheels with I_yy ≤ 2 I_xx, both frames' centres of mass
    /// above the ground, and a positive definite mass matrix. Returns the
    /// rules broken within measurement noise
    /// ([`crate::tolerances::MEASUREMENT_NOISE_RELATIVE`]) as warnings.
    pub fn validate(&self) -> Result<Vec<ParameterWarning>, ParameterError> {
        files::check(
            &self.parameters,
            |i| (Parameters::FIELDS[i], None),
            Validation::Strict,
        )
        .map_err(|mut e| {
            e.file.clone_from(&self.source);
            e
        })
    }

    /// M, C1, K0 and K2 of this bicycle, from the generated closed forms
    /// (at [`Bicycle::evaluated`]).
    #[inline]
    pub fn canonical(&self) -> Canonical {
        self.evaluated().canonical()
    }

    /// The parameters the closed forms are evaluated at: these, except
    /// that a skate wheel (radius 0, no mass, I_yy = 0: the two-mass
    /// skate's) is given radius 1. That moves no entry of M, C1, K0, K2:
    /// with m = I_yy = 0 every appearance of a wheel's radius is
    /// multiplied by m or divides I_yy (`derive verify` proves the 16
    /// entries free of r), while at r = 0 the gyrostatic coefficient
    /// S = I_yy / r would be 0/0; its limit, 0, is what radius 1 gives.
    #[inline]
    pub fn evaluated(&self) -> Parameters {
        evaluated(&self.parameters)
    }
}

/// [`Bicycle::evaluated`] of a parameter set.
#[inline]
pub(crate) fn evaluated(p: &Parameters) -> Parameters {
    let mut p = *p;
    if has_skate_wheel(&p) {
        if files::is_skate(p.r_r, p.m_r, p.i_ryy) {
            p.r_r = 1.0;
        }
        if files::is_skate(p.r_f, p.m_f, p.i_fyy) {
            p.r_f = 1.0;
        }
    }
    p
}

/// Whether either wheel is a skate's: radius 0, no mass, I_yy = 0.
#[inline]
pub(crate) fn has_skate_wheel(p: &Parameters) -> bool {
    files::is_skate(p.r_r, p.m_r, p.i_ryy) || files::is_skate(p.r_f, p.m_f, p.i_fyy)
}

impl From<Parameters> for Bicycle {
    /// A bicycle with these parameters, no uncertainties, name or source.
    /// The parameters are not checked: see [`Bicycle::validate`].
    fn from(parameters: Parameters) -> Self {
        Bicycle {
            parameters,
            uncertainties: ByParameter([None; 26]),
            speed: None,
            speed_uncertainty: None,
            name: None,
            source: None,
            gains: None,
            principal: None,
            warnings: Vec::new(),
        }
    }
}
