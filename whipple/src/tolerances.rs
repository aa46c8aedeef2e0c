//! Every tolerance and iteration cap of the numerics, in one place.
//!
//! The stability analysis works in f64 from the generated closed forms;
//! these constants say how close is close enough and how long an iteration
//! may run. They are documented here so that a result can be judged by
//! what it was asked to meet.

/// A root of the Hurwitz determinant is a weave speed when the eigenvalue
/// nearest the imaginary axis there is complex and its real part is at
/// most this, relative to the largest eigenvalue magnitude (at least 1).
/// The determinant also vanishes where two real roots are opposite (±σ);
/// this tells the two apart.
pub const WEAVE_AXIS_RELATIVE: f64 = 1e-6;

/// Newton's method on P = ∂P/∂s = 0 for a double root (s, v) stops when
/// both steps are below this, relative to |s| and |v| (at least 1).
pub const DOUBLE_ROOT_RELATIVE: f64 = 1e-15;

/// Where rounding stops Newton's method short of [`DOUBLE_ROOT_RELATIVE`]
/// (a step no smaller than half the one before: the iterates cycle at the
/// rounding floor), the double root is accepted when the step is below
/// this, relative as above. A double root is ill-conditioned (a square-root
/// singularity), so its floor can lie well above one ulp: 6e-14 for the
/// benchmark bicycle with zero trail.
pub const DOUBLE_ROOT_FLOOR_RELATIVE: f64 = 1e-10;

/// Newton steps allowed for a double root; without convergence by then
/// the discriminant's root is kept unrefined.
pub const DOUBLE_ROOT_MAX_ITERATIONS: usize = 50;

/// The real eigenvalues are counted at v ± this step around each root v
/// of the discriminant, relative to v (at least 1 m/s), and a refined
/// double root is kept when Newton moved it by less than this relative.
pub const DOUBLE_ROOT_SIDE_STEP: f64 = 1e-6;

/// Besides the discriminant's roots, the real eigenvalues are counted at
/// this many speeds spaced logarithmically from [`DOUBLE_ROOT_SCAN_FROM`]
/// to four times the largest critical speed (at least 400 m/s), so that a
/// v_d the discriminant loses to cancellation is still found.
pub const DOUBLE_ROOT_SCAN_POINTS: usize = 256;

/// The lowest speed of that scan, m/s.
pub const DOUBLE_ROOT_SCAN_FROM: f64 = 1e-3;

/// Safeguarded Newton steps allowed when refining a bracketed real root of
/// a polynomial in the speed; after them the bracket is only bisected,
/// which closes it to one ulp within 64 steps, so every root is resolved.
pub const POLY_ROOT_MAX_ITERATIONS: usize = 200;

/// The most balancing sweeps before the QR iteration on a companion
/// matrix (two or three are usual); balancing only improves accuracy, so
/// stopping early changes no eigenvalue, and a matrix whose norms
/// overflow (a parameter set accepted with warnings, 1e209 kg m²) need
/// not settle.
pub const BALANCE_MAX_SWEEPS: usize = 64;

/// The most QR sweeps nalgebra's Schur decomposition may take for the
/// eigenvalues of a state matrix or a turn's Jacobian (a few per
/// eigenvalue is usual); beyond it the eigenvalues are an error, not a
/// hang.
pub const SCHUR_MAX_ITERATIONS: usize = 10_000;

/// Newton's method on the resolvent cubic of the quartic: steps taken.
pub const CUBIC_NEWTON_STEPS: usize = 3;

/// Two eigenvalues smaller than this times the other two are recomputed
/// from the quadratic factor that remains when the large pair is divided
/// out (the quartic's closed form loses them to rounding).
pub const DEFLATION_GAP: f64 = 1e-3;

/// Newton steps allowed to polish each eigenvalue on the quartic itself.
pub const QUARTIC_POLISH_STEPS: usize = 4;

/// An eigenvalue is polished only where the quartic's residual exceeds
/// this many ulps of the sum of |a_k| |s|^k (rounding noise).
pub const QUARTIC_NOISE_ULPS: f64 = 8.0;

/// Polishing stops when |step|² is below this times |s|².
pub const QUARTIC_POLISH_STEP_SQUARED: f64 = 1e-30;

/// The inertia rules of validation (triangle inequality, I_yy ≤ 2 I_xx)
/// allow this relative slack, so that a flat disc or a rod measured in
/// round numbers is accepted.
pub const VALIDATION_RELATIVE: f64 = 1e-12;

/// Measured inertias break the triangle inequality (and a wheel's
/// I_yy ≤ 2 I_xx, or I_zz = I_xx) by a few percent through measurement
/// noise: BicycleParameters' Browser by 2.3 %, Yellow by 1.6 %. A rule
/// broken by at most this, relative to its limit, is a warning that states
/// the margin; beyond it, an error.
pub const MEASUREMENT_NOISE_RELATIVE: f64 = 0.05;

/// A speed or an eigenvalue is refused a derivative (it is a multiple
/// root, where the derivative is unbounded) when the terms of the
/// polynomial that defines it exceed its slope there, times the root, by
/// more than this. The quotient of the implicit-function theorem then
/// carries a relative error of about this times 1e-16, and it blows up
/// as the roots merge: for the benchmark bicycle the condition is below
/// 11 for every eigenvalue from 1 % above v_d on and 2.2e7 at v_d.
pub const SENSITIVITY_CONDITION_LIMIT: f64 = 1e6;

/// The design ascent takes at most this many steps.
pub const DESIGN_MAX_ITERATIONS: usize = 500;

/// Its first step, as a fraction of the bounds' width; each accepted step
/// doubles the next (to at most half the width), each rejected one halves
/// it, and the ascent stops when no step above 1e-12 of the width improves
/// the objective.
pub const DESIGN_STEP_RELATIVE: f64 = 0.05;

/// While a design is nowhere self-stable, its margin is taken at the best
/// of this many speeds evenly spread up to the largest speed of interest.
pub const DESIGN_SPEEDS: usize = 40;

/// Points on the way from 0 to Newton's pitch at which
/// [`crate::Bicycle::pitch`] looks for a sign change of the front contact's
/// height (a root nearer 0 that Newton stepped past): ⌈|θ_B| /
/// [`PITCH_SCAN_SPACING`]⌉ of them, at least 1 and at most this many.
pub const PITCH_SCAN_STEPS: usize = 64;

/// The widest spacing of those points, rad: 64 points over the half
/// radian of the largest pitch of an ordinary bicycle. A pitch of a few
/// milliradians (a bicycle in a turn) is checked at a few points, not 64:
/// two roots of the front contact's height that close together would be
/// a front wheel touching the ground tangentially, where the constraint
/// does not fix the pitch anyway.
pub const PITCH_SCAN_SPACING: f64 = 0.008;

/// How many values across a design variable's bounds are checked against
/// the physical rules before the bounds are narrowed to the valid ones.
pub const DESIGN_BOUND_SAMPLES: usize = 256;

/// Bisections that locate the end of a design variable's valid values
/// (2⁻⁶⁰ of the sample spacing).
pub const DESIGN_BOUND_BISECTIONS: usize = 60;
