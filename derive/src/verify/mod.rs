//! `derive verify`: the two derivations and Appendix A, proven equal.
//!
//! The first-principles route ([`crate::bodies`]) and the Appendix B route
//! ([`crate::closed_forms::derive`]) are run, Appendix A is read from its transcription
//! ([`appendix_a`]), and every pair that should be identical is
//! compared exactly: the difference, with each intermediate quantity
//! replaced by its definition and sin λ, cos λ by two symbols s, c, is
//! brought over a common denominator; its numerator, a polynomial,
//! reduced modulo s² + c² = 1 (every c² by 1 − s²), must be 0. That test
//! is complete: a rational function is zero exactly when its numerator
//! is, and the reduced numerator A(s) + c B(s) vanishes on the unit
//! circle exactly when A and B are zero polynomials (each s in (−1, 1)
//! comes with both c and −c). Where every denominator is a variable or a
//! sum of variables, [`Identity::holds_quickly`] tries a Laurent
//! polynomial's expansion first (the gradients, the leaning rider, the
//! Jacobian and the nonlinear checks: 0.8 s less of the dev-profile
//! `verify`). The gradients' proof takes that normal form of the programs
//! statement by statement, each shared statement expanded once
//! ([`gradients`]: 1.0 s less again).

pub mod appendix_a;
pub mod jacobian;
pub mod principal;
pub mod rider;

use std::time::Instant;

use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};
use symbolica::id::Replacement;

use crate::appendix_b::{balances, constraints};
use crate::bodies::series::reduce_unit_circle;
use crate::bodies::{self, FirstPrinciples};
use crate::canonical::MATRICES;
use crate::closed_forms::Derivation;
use crate::closed_forms::characteristic::{pencil, power_coefficient, substitute_entries};
use crate::closed_forms::programs::Programs;
use crate::model::definitions::InParameters;
use crate::model::symbols::{self, expr};
use crate::program::Program;

/// Whether `a − b` is identically zero, once every intermediate quantity
/// is written in the parameters.
pub fn identical(a: &Atom, b: &Atom, definitions: &[(Symbol, Atom)]) -> Result<bool, String> {
    Identity::new(definitions)?.holds(a, b)
}

/// The exact identity test of [`identical`], its definitions written in
/// the parameters once for any number of tests.
pub struct Identity {
    in_parameters: InParameters,
    trig: Vec<Replacement>,
    sin: Symbol,
    cos: Symbol,
}

impl Identity {
    pub fn new(definitions: &[(Symbol, Atom)]) -> Result<Identity, String> {
        let syms = bodies::symbols();
        let (sin, cos) = (syms.sin_lambda, syms.cos_lambda);
        let trig = [
            (expr("sin(lambda)")?, Atom::var(sin)),
            (expr("cos(lambda)")?, Atom::var(cos)),
        ]
        .iter()
        .map(|(from, to)| Replacement::new(from.to_pattern(), to.to_pattern()))
        .collect();
        Ok(Identity {
            in_parameters: InParameters::new(definitions.iter().map(|(s, d)| (*s, d))),
            trig,
            sin,
            cos,
        })
    }

    /// Whether `a − b` is identically zero.
    pub fn holds(&self, a: &Atom, b: &Atom) -> Result<bool, String> {
        Ok(self
            .difference(a, b)
            .is_none_or(|d| self.vanishes_over_common_denominator(&d)))
    }

    /// `a − b` in the parameters, sin λ and cos λ as two symbols; `None`
    /// where it is zero as written (the normal form cancels them).
    fn difference(&self, a: &Atom, b: &Atom) -> Option<Atom> {
        let difference = a - b;
        (!difference.is_zero()).then(|| {
            self.in_parameters
                .of(&difference)
                .replace_multiple(&self.trig)
        })
    }

    /// The test of [`Identity::holds`] on a [`Identity::difference`]:
    /// over a common denominator, its numerator reduced on the unit circle.
    fn vanishes_over_common_denominator(&self, difference: &Atom) -> bool {
        let difference = difference.together();
        if difference.is_zero() {
            return true;
        }
        let numerator = numerator(&difference).expand();
        reduce_unit_circle(&numerator, self.sin, self.cos).is_zero()
    }

    /// The Laurent route of [`Identity::holds_quickly`] on a
    /// [`Identity::difference`]; `None` where it does not apply.
    fn vanishes_as_laurent(&self, difference: &Atom) -> Option<bool> {
        let normal = laurent_normal_form(difference)?;
        Some(reduce_unit_circle(&normal, self.sin, self.cos).is_zero())
    }

    /// The test of [`Identity::holds`], by a quicker route where it
    /// applies: when every denominator of `a − b` is a variable or a sum
    /// of variables (the gradients' are `w`, `r_F`, `m_H + m_F`), each
    /// such sum is renamed by eliminating one of its variables (`m_F = σ −
    /// m_H`, an invertible change of variables), so the difference is a
    /// Laurent polynomial, whose normal form `expand()` gives without the
    /// greatest common divisors of `together()`: reduced on the unit
    /// circle it is zero exactly when the identity holds. Where the route
    /// does not apply, and wherever it does not give zero, `holds`
    /// decides.
    pub fn holds_quickly(&self, a: &Atom, b: &Atom) -> Result<bool, String> {
        Ok(self.difference(a, b).is_none_or(|d| {
            self.vanishes_as_laurent(&d) == Some(true) || self.vanishes_over_common_denominator(&d)
        }))
    }

    /// The quicker route of [`Identity::holds_quickly`] alone: whether `a
    /// − b` is zero where the route applies (the answer is exact either
    /// way: the Laurent expansion and the unit-circle reduction are normal
    /// forms), `None` where it does not.
    pub fn laurent_route(&self, a: &Atom, b: &Atom) -> Option<bool> {
        match self.difference(a, b) {
            None => Some(true),
            Some(d) => self.vanishes_as_laurent(&d),
        }
    }
}

/// The expanded form of `e` as a Laurent polynomial (each monomial's
/// powers merged, like monomials collected: zero exactly when `e` is),
/// when each base raised to a negative power is a variable or a sum of
/// distinct variables and the sums share no variable. The last variable
/// `x` of each sum `S = y + … + x` is replaced by `σ − y − …` for a symbol
/// σ of its own, so that `S` becomes `σ`, and the result expanded.
/// `None` where `e` is not of that kind (a function, a fractional power,
/// another denominator).
fn laurent_normal_form(e: &Atom) -> Option<Atom> {
    let mut sums: Vec<Vec<Symbol>> = Vec::new();
    collect_denominators(e.as_view(), &mut sums)?;
    let values: Vec<(Symbol, Atom)> = renamed_sums(&sums)?
        .into_iter()
        .map(|(last, _, value)| (last, value))
        .collect();
    let renamed = InParameters::new(values.iter().map(|(s, v)| (*s, v))).of(e);
    // Every denominator is now a variable: `expand()` merges the powers
    // of each monomial and collects like monomials.
    let mut left = Vec::new();
    collect_denominators(renamed.as_view(), &mut left)?;
    left.is_empty().then(|| renamed.expand())
}

/// The renaming of [`laurent_normal_form`] for the sums `sums` (each as
/// its variables): for each, its last variable, the symbol σ of its own,
/// and the last variable's value `σ − y − …`. `None` where two sums share
/// a variable (the renaming would not be invertible).
fn renamed_sums(sums: &[Vec<Symbol>]) -> Option<Vec<(Symbol, Symbol, Atom)>> {
    let all: Vec<Symbol> = sums.iter().flatten().copied().collect();
    let mut distinct = all.clone();
    distinct.sort();
    distinct.dedup();
    if distinct.len() != all.len() {
        return None;
    }
    Some(
        sums.iter()
            .enumerate()
            .map(|(i, vars)| {
                let (last, rest) = vars.split_last().expect("a sum has terms");
                let sigma = symbols::named(&format!("verify_sum_{i}"));
                let value = rest
                    .iter()
                    .fold(Atom::var(sigma), |acc, v| acc - Atom::var(*v));
                (*last, sigma, value)
            })
            .collect(),
    )
}

/// The sums of variables raised to a negative power in `e`, each once,
/// as their variables; `None` at a function, a power that is not an
/// integer, or a negative power of anything but a variable or such a sum.
fn collect_denominators(e: AtomView, sums: &mut Vec<Vec<Symbol>>) -> Option<()> {
    match e {
        AtomView::Num(_) | AtomView::Var(_) => Some(()),
        AtomView::Add(a) => a.iter().try_for_each(|t| collect_denominators(t, sums)),
        AtomView::Mul(m) => m.iter().try_for_each(|f| collect_denominators(f, sums)),
        AtomView::Pow(p) => {
            let (base, exp) = p.get_base_exp();
            let n = i64::try_from(exp).ok()?;
            if n >= 0 {
                return collect_denominators(base, sums);
            }
            match base {
                AtomView::Var(_) => Some(()),
                AtomView::Add(a) => {
                    let vars = a
                        .iter()
                        .map(|t| match t {
                            AtomView::Var(v) => Some(v.get_symbol()),
                            _ => None,
                        })
                        .collect::<Option<Vec<Symbol>>>()?;
                    if !sums.contains(&vars) {
                        sums.push(vars);
                    }
                    Some(())
                }
                _ => None,
            }
        }
        _ => None,
    }
}

/// The numerator of a quotient as `together()` writes it: the factors
/// that are not a power with a negative exponent.
fn numerator(quotient: &Atom) -> Atom {
    let denominator = |f: AtomView| match f {
        AtomView::Pow(p) => {
            let (_, exp) = p.get_base_exp();
            matches!(exp, AtomView::Num(_)) && exp.to_string().starts_with('-')
        }
        _ => false,
    };
    match quotient.as_view() {
        AtomView::Mul(m) => m
            .iter()
            .filter(|f| !denominator(*f))
            .fold(Atom::num(1), |acc, f| acc * f.to_owned()),
        v if denominator(v) => Atom::num(1),
        _ => quotient.clone(),
    }
}

/// One comparison and its outcome.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Check {
    /// What is compared, in the paper's notation: `M_φδ`, `(B.2) yaw`.
    pub name: String,
    /// The pairs compared, e.g. "first principles = Appendix A".
    pub pairs: Vec<(String, bool)>,
}

impl Check {
    pub fn agrees(&self) -> bool {
        self.pairs.iter().all(|(_, ok)| *ok)
    }
}

/// Everything `verify` compared, in order, with the derived pitch.
#[derive(Debug, Clone)]
pub struct Report {
    /// Kinematics, balances and the work of the contact forces: first
    /// principles against Appendix B.
    pub kinematics: Vec<Check>,
    /// The 16 entries and (5.2): first principles, Appendix B, Appendix A.
    pub entries: Vec<Check>,
    /// The nonlinear equations linearized about upright straight running,
    /// against Appendix A and Appendix B: the third route.
    pub nonlinear: Vec<Check>,
    /// Moore's principal parameterization: the conversion to the
    /// benchmark parameters and its Jacobian.
    pub principal: Vec<Check>,
    /// The leaning rider: its emitted program, and locked.
    pub rider: Vec<Check>,
    /// θ_B to second order, from the front-contact condition, simplified
    /// as the LaTeX appendix prints it.
    pub pitch: Atom,
    /// Run time, seconds: the first-principles derivation, the Appendix-B
    /// derivation, and the comparisons (zero when not timed).
    pub seconds: Timing,
}

/// Where `verify`'s run time goes, in seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timing {
    pub first_principles: f64,
    pub appendix_b: f64,
    /// Deriving and lowering the nonlinear equations.
    pub nonlinear: f64,
    pub proof: f64,
}

impl std::fmt::Display for Timing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.3} s: first principles {:.3} s, Appendix B {:.3} s, nonlinear {:.3} s, proof {:.3} s",
            self.first_principles + self.appendix_b + self.nonlinear + self.proof,
            self.first_principles,
            self.appendix_b,
            self.nonlinear,
            self.proof
        )
    }
}

impl Report {
    pub fn checks(&self) -> impl Iterator<Item = &Check> {
        self.kinematics
            .iter()
            .chain(&self.entries)
            .chain(&self.nonlinear)
            .chain(&self.principal)
            .chain(&self.rider)
    }

    /// The checks that do not agree.
    pub fn failures(&self) -> Vec<&Check> {
        self.checks().filter(|c| !c.agrees()).collect()
    }

    /// The report as `derive verify` prints it.
    pub fn render(&self) -> String {
        let mut out = String::new();
        let width = self
            .checks()
            .map(|c| c.name.chars().count())
            .max()
            .unwrap_or(0);
        let line = |out: &mut String, c: &Check| {
            let verdict = if c.agrees() { "agree " } else { "DIFFER" };
            let pairs: Vec<String> = c
                .pairs
                .iter()
                .map(|(p, ok)| {
                    if *ok {
                        p.clone()
                    } else {
                        p.replace(" = ", " ≠ ")
                    }
                })
                .collect();
            out.push_str(&format!(
                "  {verdict}  {} {}\n",
                padded(&c.name, width),
                pairs.join(", ")
            ));
        };
        out.push_str("Kinematics and balances, from the four bodies, against Appendix B:\n");
        for c in &self.kinematics {
            line(&mut out, c);
        }
        out.push_str("\nM, C1, K0, K2 and (5.2), all three routes, exact:\n");
        for c in &self.entries {
            line(&mut out, c);
        }
        if !self.nonlinear.is_empty() {
            out.push_str(
                "\nThe nonlinear equations (the emitted programs), linearized exactly about upright straight running, and their Jacobian there:\n",
            );
            for c in &self.nonlinear {
                line(&mut out, c);
            }
        }
        if !self.principal.is_empty() {
            out.push_str("\nMoore's principal parameterization, converted to the benchmark one:\n");
            for c in &self.principal {
                line(&mut out, c);
            }
        }
        if !self.rider.is_empty() {
            out.push_str(
                "\nThe models with bodies beyond the four (the leaning rider: a fifth body on a hinge of the rear frame), from their descriptions:\n",
            );
            for c in &self.rider {
                line(&mut out, c);
            }
        }
        let total = self.checks().count();
        let failures = self.failures();
        out.push_str(&format!(
            "\nrear-frame pitch from the front contact: θ_B = {}\n",
            self.pitch
        ));
        if failures.is_empty() {
            out.push_str(&format!(
                "all {total} checks agree exactly ({})\n",
                self.seconds
            ));
        } else {
            let names: Vec<&str> = failures.iter().map(|c| c.name.as_str()).collect();
            out.push_str(&format!(
                "{} of {total} checks DIFFER: {} ({})\n",
                failures.len(),
                names.join(", "),
                self.seconds
            ));
        }
        out
    }
}

/// `text` padded with spaces to `width` columns; combining marks (the
/// dot of ψ̇) take no column.
fn padded(text: &str, width: usize) -> String {
    let columns = text
        .chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count();
    format!("{text}{}", " ".repeat(width.saturating_sub(columns)))
}

const FIRST: &str = "first principles";
const B: &str = "Appendix B";
const A: &str = "Appendix A";

/// Runs both derivations and compares them with each other and with
/// Appendix A. Call on the symbolica worker.
pub fn run() -> Result<Report, String> {
    let clock = Instant::now();
    let first = bodies::derive()?;
    let first_principles = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let paper = crate::closed_forms::derive()?;
    let appendix_b = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let programs = Programs::of(&paper)?;
    let mut report = compare(&first, &paper, &programs)?;
    let at = report
        .entries
        .iter()
        .position(|c| c.name.starts_with("LaTeX"))
        .unwrap_or(report.entries.len());
    let gradients =
        crate::tools::timing::phase("  proof: the gradients", || gradients(&paper, &programs))?;
    report.entries.splice(at..at, gradients);
    let proof = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let derived = crate::nonlinear::derive()?;
    let nonlinear = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let linearized =
        crate::tools::timing::phase("  proof: linearizing the nonlinear programs", || {
            crate::nonlinear::linearize::linearize(&derived)
        })?;
    report.nonlinear = crate::tools::timing::phase("  proof: the nonlinear checks", || {
        nonlinear_checks(&linearized, &paper)
    })?;
    let program = crate::nonlinear::jacobian(&derived)?;
    report.nonlinear.extend(crate::tools::timing::phase(
        "  proof: the Jacobian at upright",
        || jacobian::checks(&program, &paper),
    )?);
    let conversion = crate::principal::derive()?;
    report.principal =
        crate::tools::timing::phase("  proof: the principal parameterization", || {
            principal::checks(&conversion)
        })?;
    report.rider = crate::tools::timing::phase("  proof: the leaning rider", || {
        let model = bodies::linear::derive(&crate::models::rider_lean::MODEL)?;
        let program = model.program("rider")?;
        let mut checks = rider::checks(&first, &model, &program)?;
        checks.push(rider::nonlinear_check(&model)?);
        Ok::<_, String>(checks)
    })?;
    report.seconds = Timing {
        first_principles,
        appendix_b,
        nonlinear,
        proof: proof + clock.elapsed().as_secs_f64(),
    };
    Ok(report)
}

/// The comparisons of [`run`], on given results (the tests tamper with
/// them to see each check fail).
pub fn compare(
    first: &FirstPrinciples,
    paper: &Derivation,
    programs: &Programs,
) -> Result<Report, String> {
    use crate::tools::timing::phase;
    let identity = Identity::new(&paper.definitions)?;
    let same = |a: &Atom, b: &Atom| identity.holds(a, b);
    let transcribed = transcribed_entries()?;
    let mut entries = phase("  proof: the entries", || entry_checks(first, paper, &same))?;
    entries.extend(phase("  proof: the characteristic polynomial", || {
        characteristic_checks(paper, &transcribed, &same)
    })?);
    entries.extend(phase(
        "  proof: transfer numerators, controllability",
        || control_checks(paper, &transcribed, &same),
    )?);
    entries.extend(phase("  proof: the programs", || {
        program_checks(paper, programs, &transcribed, &same)
    })?);
    entries.extend(phase("  proof: the LaTeX forms", || {
        displayed(paper, &same)
    })?);
    let forward = expr(appendix_a::FORWARD_INERTIA)?;
    entries.push(Check {
        name: "(5.2) forward inertia".into(),
        pairs: three_ways(
            &first.canonical.forward_inertia,
            &paper.simplified.forward_inertia,
            &forward,
            &same,
        )?,
    });
    Ok(Report {
        kinematics: kinematics_checks(first, &same)?,
        entries,
        nonlinear: Vec::new(),
        principal: Vec::new(),
        rider: Vec::new(),
        pitch: paper.pitch.clone(),
        seconds: Timing::default(),
    })
}

/// Whether two expressions agree: [`identical`] over the derivation's
/// definitions.
type Same<'a> = dyn Fn(&Atom, &Atom) -> Result<bool, String> + 'a;

/// The pair `x = y` and whether `a` and `b` agree.
fn pair(same: &Same, a: &Atom, b: &Atom, x: &str, y: &str) -> Result<(String, bool), String> {
    Ok((format!("{x} = {y}"), same(a, b)?))
}

/// The 16 entries of Appendix A as transcribed, `[matrix][2 row + col]`.
fn transcribed_entries() -> Result<[[Atom; 4]; 4], String> {
    let mut entries: [[Atom; 4]; 4] = Default::default();
    for (m, row) in entries.iter_mut().enumerate() {
        for (k, e) in row.iter_mut().enumerate() {
            *e = expr(appendix_a::ENTRIES[m][k]).map_err(|e| {
                format!(
                    "({}) {}: {e}",
                    MATRICES[m].equation(),
                    MATRICES[m].entry_unicode(k)
                )
            })?;
        }
    }
    Ok(entries)
}

/// The kinematics and balances of the first-principles route against
/// Appendix B's (B.1)–(B.6), and the contact forces' work.
fn kinematics_checks(first: &FirstPrinciples, same: &Same) -> Result<Vec<Check>, String> {
    let s = symbols::symbols();
    let kinematics = constraints::derive()?;
    let mut checks = Vec::new();
    // (B.4) as the paper states it, ẏ_P − v ψ = 0, solved for ẏ_P.
    let rear = crate::tools::algebra::solve_linear(&expr(constraints::REAR_CONTACT)?, s.y_p[1])?;
    checks.push(Check {
        name: "(B.4) ẏ_P".into(),
        pairs: vec![pair(same, &first.rear_lateral_speed, &rear, FIRST, B)?],
    });
    let front = expr(constraints::FRONT_CONTACT_POSITION)? - Atom::var(s.y_p[0]);
    checks.push(Check {
        name: "(B.5) y_Q − y_P".into(),
        pairs: vec![pair(same, &first.front_contact_lateral, &front, FIRST, B)?],
    });
    checks.push(Check {
        name: "(B.6) ψ̇".into(),
        pairs: vec![pair(same, &first.yaw_rate, &kinematics.psi_d, FIRST, B)?],
    });
    for (balance, derived) in [balances::LEAN, balances::YAW, balances::STEER]
        .iter()
        .zip(&first.balances)
    {
        checks.push(Check {
            name: format!("({}) {} balance", balance.equation, balance.name),
            pairs: vec![pair(same, derived, &balance.residual()?, FIRST, B)?],
        });
    }
    let working = &first.working_contact_forces;
    checks.push(Check {
        name: "contact forces do no work".into(),
        pairs: vec![(
            if working.is_empty() {
                "none in the constrained equations".to_string()
            } else {
                format!(
                    "constrained equations = {} (should be none)",
                    working.join(", ")
                )
            },
            working.is_empty(),
        )],
    });
    Ok(checks)
}

/// The 16 entries, three ways, and the intermediates the code computes
/// from their expansion against their definitions.
fn entry_checks(
    first: &FirstPrinciples,
    paper: &Derivation,
    same: &Same,
) -> Result<Vec<Check>, String> {
    let transcribed = transcribed_entries()?;
    let mut entries = Vec::new();
    for (m, matrix) in MATRICES.iter().enumerate() {
        for (k, transcribed) in transcribed[m].iter().enumerate() {
            entries.push(Check {
                name: matrix.entry_unicode(k),
                pairs: three_ways(
                    &first.canonical.entries[m][k],
                    &paper.simplified.entries[m][k],
                    transcribed,
                    same,
                )?,
            });
        }
    }
    let quantities = crate::model::intermediates::INTERMEDIATES.iter();
    for (q, ((_, def), (_, code))) in quantities.zip(paper.definitions.iter().zip(&paper.evaluated))
    {
        if def != code {
            entries.push(Check {
                name: format!("({}) {} as evaluated", q.equation, q.unicode),
                pairs: vec![pair(same, code, def, B, "its definition")?],
            });
        }
    }
    Ok(entries)
}

/// The cancellation-free capsize speed against −a00 / a02 built from the
/// transcribed entries, and every a_kj of (6.5) against the determinant.
fn characteristic_checks(
    paper: &Derivation,
    transcribed: &[[Atom; 4]; 4],
    same: &Same,
) -> Result<Vec<Check>, String> {
    let ch = &paper.characteristic;
    let a0 = |j: usize| substitute_entries(&ch.coefficients[0][j], transcribed);
    let mut entries = vec![Check {
        name: "capsize v_c²".into(),
        pairs: vec![pair(
            same,
            &(&ch.capsize_numerator / &ch.capsize_denominator),
            &(-a0(0) / a0(2)),
            B,
            &format!("−a00 / a02 of {A}"),
        )?],
    }];
    for (k, (row, evaluated)) in ch.coefficients.iter().zip(&ch.evaluated).enumerate().rev() {
        for (j, (a, e)) in row.iter().zip(evaluated).enumerate() {
            if a.is_zero() {
                continue;
            }
            entries.push(Check {
                name: format!("(6.5) a_{k}{j}"),
                pairs: vec![pair(
                    same,
                    // The code's form, over the derived entries where it uses them.
                    &substitute_entries(e, &paper.simplified.entries),
                    &substitute_entries(a, transcribed),
                    B,
                    &format!("det of {A}"),
                )?],
            });
        }
    }
    Ok(entries)
}

/// The transfer-function numerators against adj(P) of the transcribed
/// entries, and the controllability resultant against the Sylvester
/// determinant of the lean row.
fn control_checks(
    paper: &Derivation,
    transcribed: &[[Atom; 4]; 4],
    same: &Same,
) -> Result<Vec<Check>, String> {
    let ch = &paper.characteristic;
    let sv = Atom::var(symbols::symbols().s);
    let p = pencil(|m, k| transcribed[m][k].clone());
    let adjugate = [p[3].clone(), -&p[1], -&p[2], p[0].clone()];
    let numerators_agree = ch
        .numerators
        .iter()
        .zip(&adjugate)
        .map(|(n, adj)| {
            let derived = substitute_entries(
                &crate::closed_forms::characteristic::numerator_polynomial(n),
                transcribed,
            );
            same(&derived, adj)
        })
        .collect::<Result<Vec<bool>, String>>()?;
    let coefficient = |e: &Atom, k: usize| power_coefficient(&e.expand(), &sv, k);
    let row = |e: &Atom| [2, 1, 0].map(|k| coefficient(e, k));
    let ([a1, b1, c1], [a2, b2, c2]) = (row(&p[0]), row(&p[1]));
    let z = Atom::num(0);
    let sylvester = [
        [&a1, &b1, &c1, &z],
        [&z, &a1, &b1, &c1],
        [&a2, &b2, &c2, &z],
        [&z, &a2, &b2, &c2],
    ];
    let resultant = substitute_entries(
        &crate::closed_forms::characteristic::controllability_polynomial(&ch.steer_controllability),
        transcribed,
    );
    Ok(vec![
        Check {
            name: "transfer numerators".into(),
            pairs: vec![(
                format!("Appendix B = adj(M s² + v C1 s + g K0 + v² K2) of {A}"),
                numerators_agree.iter().all(|&ok| ok),
            )],
        },
        Check {
            name: "steer controllability".into(),
            pairs: vec![pair(
                same,
                &resultant,
                &determinant4(&sylvester),
                B,
                &format!("Sylvester resultant of the lean row of {A}"),
            )?],
        },
    ])
}

/// The straight-line programs the code runs, every statement inlined,
/// against the transcribed entries and the a_kj built from them.
fn program_checks(
    paper: &Derivation,
    programs: &Programs,
    transcribed: &[[Atom; 4]; 4],
    same: &Same,
) -> Result<Vec<Check>, String> {
    let all = |outcomes: Vec<bool>| outcomes.iter().all(|&ok| ok);
    let canonical = programs
        .canonical
        .inlined()
        .iter()
        .zip(transcribed.iter().flatten())
        .map(|(code, a)| same(code, a))
        .collect::<Result<Vec<bool>, String>>()?;
    let characteristic = programs
        .characteristic
        .inlined()
        .iter()
        .zip(paper.characteristic.coefficients.iter().flatten())
        .map(|(code, a)| same(code, &substitute_entries(a, transcribed)))
        .collect::<Result<Vec<bool>, String>>()?;
    let skate = skate_wheels(&programs.canonical.inlined())?;
    Ok(vec![
        skate,
        Check {
            name: "canonical() code".into(),
            pairs: vec![(
                format!("the program, inlined = the 16 entries of {A}"),
                all(canonical),
            )],
        },
        Check {
            name: "characteristic() code".into(),
            pairs: vec![(
                format!("the program, inlined = the 25 a_kj of {A}"),
                all(characteristic),
            )],
        },
    ])
}

/// A wheel with no mass and no spin inertia (m = I_yy = 0, the two-mass
/// skate's) leaves every entry independent of its radius: each r of
/// Appendix A comes multiplied by m or divides I_yy (S = I_yy / r). So the
/// analysis may evaluate such a wheel at any radius, and a skate, r = 0,
/// where S = 0/0, is the limit r → 0 with S = 0.
pub fn skate_wheels(entries: &[Atom]) -> Result<Check, String> {
    let mut pairs = Vec::new();
    for (wheel, r, m, i_yy) in [
        ("rear", "r_R", "m_R", "I_Ryy"),
        ("front", "r_F", "m_F", "I_Fyy"),
    ] {
        let [r, m, i_yy] = [r, m, i_yy].map(expr);
        let (r, m, i_yy) = (r?, m?, i_yy?);
        let free = entries.iter().all(|e| {
            let e = e
                .replace(m.clone())
                .with(Atom::num(0))
                .replace(i_yy.clone())
                .with(Atom::num(0));
            let r = r.as_view();
            !(e.contains(r) && e.expand().contains(r))
        });
        pairs.push((
            format!("{wheel} wheel with m = I_yy = 0: the 16 entries of the program are free of r"),
            free,
        ));
    }
    Ok(Check {
        name: "skate wheels".into(),
        pairs,
    })
}

/// The linearized nonlinear equations against Appendix A's transcription
/// and the Appendix B route, entry by entry, and what must vanish at
/// upright: the front contact's height, the pitch to first order, the
/// forward equation beyond m_θR θ̈_R = T_θR.
pub fn nonlinear_checks(
    linearized: &crate::nonlinear::linearize::Linearized,
    paper: &Derivation,
) -> Result<Vec<Check>, String> {
    const NL: &str = "nonlinear, linearized";
    let identity = Identity::new(&paper.definitions)?;
    let same = |a: &Atom, b: &Atom| identity.holds_quickly(a, b);
    let mut checks = vec![Check {
        name: "upright straight running".into(),
        pairs: vec![
            (
                format!("z_Q = {} (0)", linearized.residual),
                linearized.residual.is_zero(),
            ),
            (
                format!("θ_B to first order = {} (0)", linearized.pitch),
                linearized.pitch.is_zero(),
            ),
            (
                "forward equation = m_θR θ̈_R − T_θR".into(),
                linearized.forward_rest.is_zero(),
            ),
        ],
    }];
    for (m, matrix) in MATRICES.iter().enumerate() {
        for k in 0..4 {
            let transcribed = expr(appendix_a::ENTRIES[m][k])?;
            let derived = &linearized.canonical.entries[m][k];
            let mut pairs = vec![(format!("{NL} = {A}"), same(derived, &transcribed)?)];
            pairs.push((
                format!("{NL} = {B}"),
                same(derived, &paper.simplified.entries[m][k])?,
            ));
            checks.push(Check {
                name: format!("{} (nonlinear)", matrix.entry_unicode(k)),
                pairs,
            });
        }
    }
    let transcribed = expr(appendix_a::FORWARD_INERTIA)?;
    checks.push(Check {
        name: "(5.2) (nonlinear)".into(),
        pairs: vec![
            (
                format!("{NL} = {A}"),
                same(&linearized.canonical.forward_inertia, &transcribed)?,
            ),
            (
                format!("{NL} = {B}"),
                same(
                    &linearized.canonical.forward_inertia,
                    &paper.simplified.forward_inertia,
                )?,
            ),
        ],
    });
    Ok(checks)
}

/// The emitted gradients against the derivatives of the programs they
/// differentiate: `canonical()` and `characteristic()`, which [`compare`]
/// proves equal to Appendix A (equal rational functions have equal
/// derivatives, so together the two proofs give ∂/∂p of Appendix A).
/// About 1100 identities, 306 of them not 0 = 0; [`compare`] leaves them
/// to [`run`].
///
/// Both sides are brought to the Laurent normal form of
/// [`Identity::holds_quickly`] statement by statement
/// ([`Program::evaluated`] after renaming each sum in a denominator),
/// so that what the programs share is expanded once, not once in each of
/// the 306 inlined derivatives; the derivatives are taken of the
/// normal forms of the differentiated program's outputs, by the chain
/// rule through the renaming. Where that route does not apply (another
/// denominator, or a difference that is not zero there), each pair is
/// inlined and decided by [`Identity::holds_quickly`].
pub fn gradients(paper: &Derivation, programs: &Programs) -> Result<Vec<Check>, String> {
    let identity = Identity::new(&paper.definitions)?;
    let parameters = &symbols::symbols().parameters;
    let check = |name: &str, of: &str, gradient: &Program, program: &Program| {
        let shared = crate::tools::timing::phase("    gradients: shared normal forms", || {
            identity.gradient_by_statements(gradient, program, parameters)
        });
        let (agree, nonzero) = match shared {
            Some(counts) => counts,
            None => identity.gradient_inlined(gradient, program, parameters)?,
        };
        let all = program.outputs.len() * parameters.len();
        Ok::<_, String>(Check {
            name: name.into(),
            pairs: vec![(
                format!("∂/∂p of the program = ∂/∂p of {of}, inlined ({nonzero} of {all} not 0)"),
                agree == all && gradient.outputs.len() == all,
            )],
        })
    };
    Ok(vec![
        check(
            "canonical_gradient() code",
            "canonical()",
            &programs.canonical_gradient,
            &programs.canonical,
        )?,
        check(
            "characteristic_gradient() code",
            "characteristic()",
            &programs.characteristic_gradient,
            &programs.characteristic,
        )?,
    ])
}

impl Identity {
    /// The gradient proof of [`gradients`] by the shared Laurent normal
    /// forms: (pairs that agree, derivatives emitted not 0), or `None`
    /// where the route does not apply or a pair is not shown zero by it
    /// (then [`Identity::gradient_inlined`] decides every pair).
    fn gradient_by_statements(
        &self,
        gradient: &Program,
        program: &Program,
        parameters: &[Symbol],
    ) -> Option<(usize, usize)> {
        let n = program.outputs.len();
        if gradient.outputs.len() != n * parameters.len() {
            return None;
        }
        // The sums of variables in denominators, over both programs
        // inlined; each renamed by its last variable, as
        // `laurent_normal_form` does.
        let mut sums: Vec<Vec<Symbol>> = Vec::new();
        for e in gradient.inlined().iter().chain(&program.inlined()) {
            let e = e.replace_multiple(&self.trig);
            collect_denominators(e.as_view(), &mut sums)?;
        }
        let mut renaming = std::collections::HashMap::new();
        // For each parameter, the renamed sum σ it belongs to, if any.
        let mut sigma_of = std::collections::HashMap::new();
        for ((last, sigma, value), vars) in renamed_sums(&sums)?.into_iter().zip(&sums) {
            renaming.insert(last, value);
            for v in vars {
                sigma_of.insert(*v, sigma);
            }
        }
        // An output free of the statements and the renamed variables is
        // as written, not expanded: the comparison below expands where
        // the two sides differ as written.
        let laurent = |e: Atom| -> Option<Atom> {
            let mut left = Vec::new();
            collect_denominators(e.replace_multiple(&self.trig).as_view(), &mut left)?;
            left.is_empty().then_some(e)
        };
        let code: Vec<Atom> = gradient
            .evaluated(&renaming)
            .into_iter()
            .map(laurent)
            .collect::<Option<_>>()?;
        let forms: Vec<Atom> = program
            .evaluated(&renaming)
            .into_iter()
            .map(laurent)
            .collect::<Option<_>>()?;
        let (mut agree, mut nonzero) = (0, 0);
        for (j, p) in parameters.iter().enumerate() {
            for (k, f) in forms.iter().enumerate() {
                let emitted = &code[j * n + k];
                nonzero += usize::from(!emitted.is_zero());
                // ∂/∂p with the other parameters fixed, in the renamed
                // variables: p itself where it was kept, and its sum σ
                // (p = σ − …, the one eliminated, moves σ alone).
                let d = {
                    let along = |x: Symbol| {
                        if f.contains_symbol(x) {
                            f.derivative(x)
                        } else {
                            Atom::num(0)
                        }
                    };
                    match (renaming.contains_key(p), sigma_of.get(p)) {
                        (true, Some(sigma)) => along(*sigma),
                        (false, Some(sigma)) => along(*p) + along(*sigma),
                        (_, None) => along(*p),
                    }
                };
                // Equal as written (every pair here): equal.
                if *emitted != d {
                    let difference = (emitted - &d)
                        .expand()
                        .replace_multiple(&self.trig)
                        .expand();
                    if !reduce_unit_circle(&difference, self.sin, self.cos).is_zero() {
                        return None;
                    }
                }
                agree += 1;
            }
        }
        Some((agree, nonzero))
    }

    /// The gradient proof of [`gradients`] pair by pair: each derivative
    /// inlined against the derivative of the inlined program output,
    /// by [`Identity::holds_quickly`].
    fn gradient_inlined(
        &self,
        gradient: &Program,
        program: &Program,
        parameters: &[Symbol],
    ) -> Result<(usize, usize), String> {
        let (emitted, forms) = crate::tools::timing::phase("    gradients: inlining", || {
            (gradient.inlined(), program.inlined())
        });
        let (mut agree, mut nonzero) = (0, 0);
        for (j, p) in parameters.iter().enumerate() {
            for (k, f) in forms.iter().enumerate() {
                let Some(code) = emitted.get(j * forms.len() + k) else {
                    continue;
                };
                nonzero += usize::from(!code.is_zero());
                let d = f.derivative(*p);
                // Two zeros (most pairs) need no proof.
                agree +=
                    usize::from((code.is_zero() && d.is_zero()) || self.holds_quickly(code, &d)?);
            }
        }
        Ok((agree, nonzero))
    }
}

/// The determinant of a 4 × 4 matrix of expressions (Laplace expansion
/// along the first row).
fn determinant4(m: &[[&Atom; 4]; 4]) -> Atom {
    let minor3 = |cols: [usize; 3]| -> Atom {
        let e = |r: usize, c: usize| m[r + 1][cols[c]];
        e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1))
            - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0))
            + e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0))
    };
    let mut out = Atom::num(0);
    for (c, &first) in m[0].iter().enumerate() {
        let cols: Vec<usize> = (0..4).filter(|&x| x != c).collect();
        let term = first * minor3([cols[0], cols[1], cols[2]]);
        out = if c % 2 == 0 { out + term } else { out - term };
    }
    out
}

/// The LaTeX appendix's forms (the presentation rules of
/// [`crate::emit::presentation`]) against the derived expressions they
/// display: the definitions, the entries, and the rest.
fn displayed(
    paper: &Derivation,
    same: &dyn Fn(&Atom, &Atom) -> Result<bool, String>,
) -> Result<Vec<Check>, String> {
    use crate::emit::presentation::{expanded, signed_atom, structural};
    let ch = &paper.characteristic;
    let entries: Vec<&Atom> = paper.simplified.entries.iter().flatten().collect();
    let rest: Vec<(Atom, bool)> = ch
        .coefficients
        .iter()
        .flatten()
        .map(|a| (a.clone(), true))
        .chain([
            (&ch.capsize_numerator / &ch.capsize_denominator, false),
            (paper.simplified.forward_inertia.clone(), true),
            (paper.pitch.clone(), true),
        ])
        .collect();
    let syms = symbols::symbols();
    let mut polynomials: Vec<(Atom, Symbol, usize)> = ch
        .numerators
        .iter()
        .map(|n| {
            (
                crate::closed_forms::characteristic::numerator_polynomial(n),
                syms.s,
                2,
            )
        })
        .collect();
    polynomials.push((
        crate::closed_forms::characteristic::controllability_polynomial(&ch.steer_controllability),
        syms.v,
        4,
    ));
    let groups: [(&str, Vec<(Atom, bool)>); 3] = [
        (
            "LaTeX (A.1)–(A.19)",
            paper
                .definitions
                .iter()
                .map(|(_, d)| (d.clone(), false))
                .collect(),
        ),
        (
            "LaTeX M, K0, K2, C1",
            entries.into_iter().map(|e| (e.clone(), true)).collect(),
        ),
        ("LaTeX a_kj and the rest", rest),
    ];
    groups
        .into_iter()
        .map(|(name, forms)| {
            let mut wrong = Vec::new();
            for (k, (e, expand)) in forms.iter().enumerate() {
                let shown = if *expand {
                    expanded(e)?
                } else {
                    structural(e)?
                };
                if !same(&signed_atom(&shown), e)? {
                    wrong.push(k);
                }
            }
            let mut count = forms.len();
            if name == "LaTeX a_kj and the rest" {
                for (k, (e, x, degree)) in polynomials.iter().enumerate() {
                    let shown = crate::emit::presentation::polynomial_in(e, *x, *degree)?;
                    if !same(&signed_atom(&shown), e)? {
                        wrong.push(forms.len() + k);
                    }
                }
                count += polynomials.len();
            }
            let verdict = if wrong.is_empty() {
                format!("displayed = derived ({count} forms)")
            } else {
                format!("displayed = derived, except forms {wrong:?}")
            };
            Ok(Check {
                name: name.into(),
                pairs: vec![(verdict, wrong.is_empty())],
            })
        })
        .collect()
}

/// First principles = Appendix A and Appendix B = Appendix A (which
/// together make all three equal); first principles = Appendix B too
/// when one of those fails, to say which route is off.
fn three_ways(
    first: &Atom,
    appendix_b: &Atom,
    appendix_a: &Atom,
    same: &dyn Fn(&Atom, &Atom) -> Result<bool, String>,
) -> Result<Vec<(String, bool)>, String> {
    let mut pairs = vec![
        (format!("{FIRST} = {A}"), same(first, appendix_a)?),
        (format!("{B} = {A}"), same(appendix_b, appendix_a)?),
    ];
    if !(pairs[0].1 && pairs[1].1) {
        pairs.push((format!("{FIRST} = {B}"), same(first, appendix_b)?));
    }
    Ok(pairs)
}
