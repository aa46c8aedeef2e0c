//! Exact checks on the derivation itself, run through derive's symbolica
//! worker: the closed forms equal Appendix A identically, the structure
//! comes out exact, leftovers are refused, and the committed files are
//! fresh.

use derive::appendix_b::elimination;
use derive::model::definitions;
use derive::model::symbols;
use derive::sym;
use derive::symbolica::atom::{Atom, AtomCore, Symbol};
use derive::verify::appendix_a;
use whipple_tests::ENTRY_NAMES;

/// Whether `a − b` vanishes identically once every intermediate quantity is
/// replaced by its definition in the parameters.
fn identical(a: &Atom, b: &Atom, defs: &[(Symbol, Atom)]) -> bool {
    derive::verify::identical(a, b, defs).expect("identity test")
}

#[test]
fn derived_entries_equal_appendix_a_exactly() {
    let verdicts = sym(|| {
        let d = derive::derive().expect("derivation");
        let mut out = Vec::new();
        let rows = appendix_a::ENTRIES
            .iter()
            .zip(&ENTRY_NAMES)
            .zip(d.simplified.entries.iter().zip(&d.raw.entries));
        for ((paper_row, names), (simplified_row, raw_row)) in rows {
            for k in 0..4 {
                let paper = symbols::expr(paper_row[k]).expect("transcription");
                let simplified = &simplified_row[k];
                out.push((
                    names[k],
                    identical(simplified, &paper, &d.definitions),
                    identical(&raw_row[k], simplified, &d.definitions),
                ));
            }
        }
        let paper = symbols::expr(appendix_a::FORWARD_INERTIA).expect("transcription");
        out.push((
            "m_θR (5.2)",
            identical(&d.simplified.forward_inertia, &paper, &d.definitions),
            identical(
                &d.raw.forward_inertia,
                &d.simplified.forward_inertia,
                &d.definitions,
            ),
        ));
        out
    });
    for (name, paper, raw) in &verdicts {
        println!("{name:12} closed form − Appendix A = 0: {paper}; simplified = derived: {raw}");
    }
    assert_eq!(verdicts.len(), 17);
    for (name, paper, raw) in verdicts {
        assert!(paper, "{name}: the closed form differs from Appendix A");
        assert!(raw, "{name}: simplification changed the derived entry");
    }
}

#[test]
fn a_wrong_transcription_is_caught() {
    // The exact check must be able to fail: a paper entry with one sign
    // flipped is not identical to the derived one.
    let caught = sym(|| {
        let d = derive::derive().expect("derivation");
        let wrong = symbols::expr("I_Alx - mu*I_Txz").expect("parse");
        !identical(&d.simplified.entries[0][1], &wrong, &d.definitions)
    });
    assert!(caught);
}

/// The proof's quicker identity test (a Laurent polynomial's expansion
/// where every denominator is a variable or a sum of variables) gives the
/// `together()` test's verdict, on both sides of each route: identities
/// and non-identities with such denominators, with sin² λ + cos² λ = 1
/// needed, and with denominators it leaves to `together()`.
#[test]
fn the_quick_identity_test_agrees_with_together() {
    // (a, b, a = b, whether the quick route applies)
    let cases = [
        ("m_H/(m_H + m_F) + m_F/(m_H + m_F)", "1", true, true),
        ("m_H/(m_H + m_F)", "1", false, true),
        (
            "(m_H + m_F)^(-2)*(m_H^2 + 2*m_H*m_F + m_F^2)/w",
            "1/w",
            true,
            true,
        ),
        (
            "(sin(lambda)^2 + cos(lambda)^2)/(r_F*(m_H + m_F))",
            "1/(r_F*(m_H + m_F))",
            true,
            true,
        ),
        ("sin(lambda)^2/r_F", "1/r_F", false, true),
        ("(1/w + m_R)^2*w^2", "1 + 2*m_R*w + m_R^2*w^2", true, true),
        ("(1/w + m_R)^2*w", "1 + 2*m_R*w + m_R^2*w^2", false, true),
        // Left to together(): sums that share a variable, a coefficient
        // in a sum, a function.
        (
            "1/(m_H + m_F) + 1/(m_F + m_R)",
            "(m_H + 2*m_F + m_R)/((m_H + m_F)*(m_F + m_R))",
            true,
            false,
        ),
        ("(m_H^2 - m_F^2)/(m_H - m_F)", "m_H + m_F", true, false),
        ("(m_H^2 - m_F^2)/(m_H - m_F)", "m_H - m_F", false, false),
        ("sqrt(w)*(1 + m_R)", "sqrt(w) + sqrt(w)*m_R", true, false),
    ];
    let verdicts = sym(move || {
        let identity = derive::verify::Identity::new(&[]).expect("no definitions");
        cases.map(|(a, b, want, applies)| {
            let (a, b) = (
                symbols::expr(a).expect("parse"),
                symbols::expr(b).expect("parse"),
            );
            let route = identity.laurent_route(&a, &b);
            let quick = identity.holds_quickly(&a, &b).expect("quick test");
            let careful = identity.holds(&a, &b).expect("together test");
            let want_route = applies.then_some(want);
            (
                a.to_string(),
                b.to_string(),
                route,
                want_route,
                quick,
                careful,
                want,
            )
        })
    });
    for (a, b, route, want_route, quick, careful, want) in verdicts {
        assert_eq!(careful, want, "together(): {a} = {b}");
        assert_eq!(route, want_route, "the Laurent route: {a} = {b}");
        assert_eq!(quick, want, "the quick test: {a} = {b}");
    }
}

#[test]
fn structural_zeros_and_symmetric_pairs_are_exact() {
    let (zeros, pairs) = sym(|| {
        let d = derive::derive().expect("derivation");
        let e = &d.simplified.entries;
        // C1_φφ, K2_φφ, K2_δφ
        let zeros = [e[1][0].is_zero(), e[3][0].is_zero(), e[3][2].is_zero()];
        // M_φδ = M_δφ and K0_φδ = K0_δφ as expressions, not just in value.
        let pairs = [e[0][1] == e[0][2], e[2][1] == e[2][2]];
        (zeros, pairs)
    });
    assert_eq!(zeros, [true; 3], "C1_φφ, K2_φφ, K2_δφ must be exact zeros");
    assert_eq!(
        pairs, [true; 2],
        "M and K0 must be symmetric as expressions"
    );
}

#[test]
fn kinematics_are_b6_and_b7() {
    let ok = sym(|| {
        let k = derive::appendix_b::constraints::derive().expect("constraints");
        let b6 = symbols::expr("(v*delta + c*delta_d)*cos(lambda)/w").unwrap();
        let b6_dd = symbols::expr("(v*delta_d + c*delta_dd)*cos(lambda)/w").unwrap();
        let b7 = symbols::expr("(v^2*delta + v*c*delta_d)*cos(lambda)/w").unwrap();
        [
            (&k.psi_d - b6).together().is_zero(),
            (&k.psi_dd - b6_dd).together().is_zero(),
            (&k.y_p_dd - b7).together().is_zero(),
        ]
    });
    assert_eq!(ok, [true; 3], "(B.6) ψ̇, ψ̈ and (B.7) ÿ_P");
}

/// Runs the collection on the real equations with `extra` added to the
/// lean equation and returns the error.
fn leftover(extra: &'static str) -> String {
    sym(move || {
        let k = derive::appendix_b::constraints::derive().expect("constraints");
        let mut eqs = elimination::eliminate(&k).expect("elimination");
        eqs.lean = (&eqs.lean + symbols::expr(extra).expect("parse")).expand();
        match elimination::collect(&eqs) {
            Ok(_) => String::new(),
            Err(e) => e,
        }
    })
}

#[test]
fn leftovers_are_refused() {
    let cases = [
        ("F_Fy", "F_Fy"),
        ("m_T*psi", "psi"),
        ("y_P_d", "y_P_d"),
        ("phi*phi_d", "outside the canonical form"),
        ("v^3*phi", "outside the canonical form"),
        ("g*v*phi", "neither parameters nor intermediate"),
        ("T_delta", "outside the canonical form"),
    ];
    for (extra, expected) in cases {
        let error = leftover(extra);
        println!("+ {extra:10} -> {error}");
        assert!(error.contains(expected), "adding {extra}: got {error:?}");
    }
}

#[test]
fn undeclared_symbols_are_refused() {
    let error = sym(|| symbols::expr("m_T + m_X").unwrap_err());
    assert!(error.contains("undeclared symbol `m_X`"), "{error}");
}

/// The committed generated files are what derive produces now. This reads
/// them and compares; it never rewrites the working tree.
#[test]
fn generated_files_are_fresh() {
    let files = derive::generate().expect("generate");
    let stale = derive::tools::output::stale(&derive::tools::output::workspace_root(), &files);
    assert!(
        stale.is_empty(),
        "stale generated files (run `cargo run -p derive` and commit): {stale:?}"
    );
}

#[test]
fn generation_is_deterministic() {
    assert_eq!(derive::generate().unwrap(), derive::generate().unwrap());
}

#[test]
fn generated_files_have_the_do_not_edit_header() {
    for f in derive::generate().unwrap() {
        let first = f.contents.lines().next().unwrap_or_default();
        // BibTeX reads an at sign as the start of an entry, even in a
        // comment, so the .bib says "Generated" without one.
        let marker = if f.path.ends_with(".bib") {
            "% Generated by `cargo run -p derive`"
        } else {
            "@generated by `cargo run -p derive`"
        };
        assert!(
            first.contains(marker) && first.contains("Do not edit"),
            "{}: {first}",
            f.path
        );
    }
}

/// Common subexpressions: `canonical()` computes each Appendix A quantity
/// once (named temporaries) and the entries over them; written out in the
/// parameters, every entry would recompute its quantities.
#[test]
fn shared_pieces_are_computed_once() {
    let (shared, inlined) = sym(|| {
        let d = derive::derive().expect("derivation");
        let cost = derive::closed_forms::simplify::cost;
        let quantities: usize = d.definitions.iter().map(|(_, e)| cost(e)).sum();
        let entries: usize = d.simplified.entries.iter().flatten().map(cost).sum();
        let inlined: usize = d
            .simplified
            .entries
            .iter()
            .flatten()
            .map(|e| cost(&definitions::in_parameters(e, &d.definitions)))
            .sum();
        (quantities + entries, inlined)
    });
    println!(
        "canonical(): {shared} operations with shared quantities, {inlined} with every entry written out"
    );
    assert!(shared * 3 < inlined, "{shared} vs {inlined}");
}
