//! The operation counts the generated code states (issue #16) are what its
//! text does, and fewer than the careful hand-written anchor's.

use whipple_generated::Parameters;
use whipple_tests::careful::{self, Counted};
use whipple_tests::workspace_root;

/// (additions, multiplications, divisions, negations) spelled in the body
/// of the Rust function `name` of generated/src/closed_forms.rs, and the
/// four numbers its doc comment states.
fn counts(name: &str) -> ([usize; 4], [usize; 4]) {
    let text = std::fs::read_to_string(workspace_root().join("generated/src/closed_forms.rs"))
        .expect("the generated closed forms");
    let start = text.find(&format!("fn {name}(")).expect("the program");
    let end = start + text[start..].find("\n}\n").expect("its end");
    let doc_start = text[..start].rfind("\n\n").expect("its doc comment");
    let doc: String = text[doc_start..start]
        .lines()
        .map(|l| l.trim_start_matches("///"))
        .collect();
    let stated: Vec<usize> = ["additions", "multiplications", "divisions", "negations"]
        .iter()
        .map(|what| {
            let at = doc.find(&format!(" {what}")).expect(what);
            doc[..at]
                .rsplit(|c: char| !c.is_ascii_digit())
                .next()
                .and_then(|n| n.parse().ok())
                .expect("a number")
        })
        .collect();
    // Skip the signature and the sin_cos line; drop comments.
    let body: String = text[start..end]
        .lines()
        .skip(2)
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let adds = body.matches(" + ").count() + body.matches(" - ").count();
    let multiplies = body.matches(" * ").count() + body.matches(".powi(2)").count();
    let divides = body.matches(" / ").count();
    let chars: Vec<char> = body.chars().collect();
    let negations = (0..chars.len())
        .filter(|&i| {
            chars[i] == '-'
                && chars.get(i + 1).is_some_and(|c| *c != ' ')
                && !chars[..i]
                    .iter()
                    .rev()
                    .find(|c| **c != ' ')
                    .is_some_and(|c| c.is_alphanumeric() || *c == ')' || *c == '_')
        })
        .count();
    assert!(
        !body.contains("powi(")
            || body.matches("powi(").count() == body.matches(".powi(2)").count()
    );
    (
        [adds, multiplies, divides, negations],
        [stated[0], stated[1], stated[2], stated[3]],
    )
}

#[test]
fn the_stated_counts_are_the_code() {
    for name in ["canonical_program", "characteristic_program"] {
        let (spelled, stated) = counts(name);
        assert_eq!(spelled, stated, "{name}: spelled vs stated");
    }
}

#[test]
fn canonical_does_less_than_the_careful_anchor() {
    let ([adds, multiplies, divides, _], _) = counts("canonical_program");
    let (_, anchor) = Counted::count(|| careful::canonical::<Counted>(&Parameters::benchmark()));
    println!(
        "canonical(): {adds} adds, {multiplies} multiplies, {divides} divides; careful anchor: {} adds, {} multiplies, {} divides, {} calls",
        anchor.adds, anchor.multiplies, anchor.divides, anchor.calls
    );
    assert!(
        divides * 3 <= anchor.divides,
        "{divides} vs {}",
        anchor.divides
    );
    assert!(multiplies < anchor.multiplies);
}

/// The two careful anchors compute the same matrices (to rounding), and
/// the stricter one divides 4 times.
#[test]
fn the_careful_anchors_agree() {
    use whipple_tests::{RandomBicycles, Space};
    for space in [Space::Typical, Space::Extreme] {
        for p in RandomBicycles::new(space, 7).take(2000) {
            let (a, b) = (
                careful::canonical::<f64>(&p),
                careful::canonical_with_reciprocals::<f64>(&p),
            );
            let scale = a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
                assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y} for {p:?}");
            }
        }
    }
    let (_, ops) =
        Counted::count(|| careful::canonical_with_reciprocals::<Counted>(&Parameters::benchmark()));
    assert_eq!(ops.divides, 4);
}

/// The nonlinear `dynamics` program spells the operations that
/// `nonlinear::STATE_OPERATIONS` (and its doc comment) state.
#[test]
fn the_nonlinear_counts_are_the_code() {
    let text = std::fs::read_to_string(workspace_root().join("generated/src/nonlinear.rs"))
        .expect("the generated nonlinear equations");
    let start = text.find("pub fn dynamics(").expect("dynamics");
    let end = start + text[start..].find("\n}\n").expect("its end");
    let body: String = text[start..end]
        .lines()
        .skip(1)
        .filter(|l| !l.contains("sin_cos()"))
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(
        body.matches("powi(").count(),
        body.matches(".powi(2)").count()
    );
    let spelled = [
        body.matches(" + ").count() + body.matches(" - ").count(),
        body.matches(" * ").count() + body.matches(".powi(2)").count(),
        body.matches(" / ").count(),
        body.matches(".sqrt()").count(),
    ];
    assert_eq!(spelled, whipple_generated::nonlinear::STATE_OPERATIONS);
    let doc = format!("{} additions, {} multiplications,", spelled[0], spelled[1]);
    assert!(text.contains(&doc), "the doc comment states {doc}");
}
