//! Straight-line programs: what the generated `canonical()` and
//! `characteristic()` compute, as a list of named statements.
//!
//! The derivation gives each output over Appendix A's quantities, and
//! each quantity over the parameters and earlier ones. [`Program::lower`]
//! turns that into code that does less work, keeping Appendix A's names:
//!
//! 1. only the quantities the outputs need;
//! 2. every division by a quantity x becomes a multiplication by
//!    `inv_x = 1 / x`, computed once;
//! 3. a quotient q = N / D that the outputs only need multiplied by D
//!    (m_T z_T, m_A x_A) is computed as N, without the division;
//! 4. a product of two factors that several statements share is computed
//!    once (`cos_lambda_over_w`), the most frequent pair first, until no
//!    pair is shared.
//!
//! [`Program::operations`] counts what is left.

// foldhash's hasher: the maps here are keyed by atoms and symbols and hit
// for every factor of every product, where SipHash's cost showed; nothing
// depends on their order.
use foldhash::{HashMap, HashSet};

use symbolica::atom::{Atom, AtomCore, AtomOrView, AtomView, FunctionBuilder, Symbol};
use symbolica::domains::rational::Rational;
use symbolica::id::Replacement;

use crate::model::definitions::InParameters;
use crate::model::symbols::temporary;

/// The name each symbol is printed as (foldhash's map: the printer looks
/// up every symbol it prints).
pub type Names = HashMap<Symbol, String>;

/// An expression of a program: a statement's value, by its symbol, or an
/// output, by its index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Expression {
    Statement(Symbol),
    Output(usize),
}

/// One `let name = value;` of a program.
#[derive(Debug, Clone)]
pub struct Statement {
    pub symbol: Symbol,
    pub name: String,
    pub value: Atom,
}

/// Statements in the order they are computed, then the outputs over them.
#[derive(Debug, Clone)]
pub struct Program {
    pub statements: Vec<Statement>,
    pub outputs: Vec<Atom>,
    /// The shared products [`Program::lower`] introduced.
    shared: Vec<Symbol>,
    /// Prefixed to the symbols (not the names) of the statements lowering
    /// introduces, so that programs lowered apart never share one.
    namespace: String,
}

/// A direction to differentiate a program along ([`Program::differentiate`]):
/// its name, for the derivatives' statements, and the rate of each input
/// symbol that varies along it (a parameter p: (p, 1); an angle φ read
/// as sin φ and cos φ: (sin φ, cos φ) and (cos φ, −sin φ)).
#[derive(Debug, Clone)]
pub struct Direction {
    pub name: String,
    pub seeds: Vec<(Symbol, Atom)>,
}

/// What [`Program::differentiate`] gives: the definitions (the program's
/// statements, then the derivatives' as (symbol, name, value)) and, for
/// each direction, the derivatives of the outputs asked for.
pub type Derivatives = (Vec<(Symbol, String, Atom)>, Vec<Vec<Atom>>);

/// Operation counts of a program, as the printed code does them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Operations {
    /// Additions and subtractions.
    pub adds: usize,
    pub multiplies: usize,
    pub divides: usize,
    /// Sign flips of a whole term or sum.
    pub negations: usize,
    /// Square roots.
    pub roots: usize,
}

/// A product as (base, exponent) factors; numbers have exponent 1.
type Factors = Vec<(Atom, i64)>;

/// A factor of a product, as a view into it, and its exponent.
type FactorView<'a> = (AtomView<'a>, i64);

/// The factors of a product (or lone power) as views into it, numbers
/// with exponent 1.
fn factor_views<'a>(a: AtomView<'a>) -> Vec<FactorView<'a>> {
    let one = |f: AtomView<'a>| match f {
        AtomView::Pow(p) => {
            let (base, exp) = p.get_base_exp();
            match i64::try_from(exp) {
                Ok(n) => (base, n),
                Err(_) => (f, 1),
            }
        }
        _ => (f, 1),
    };
    match a {
        AtomView::Mul(m) => m.iter().map(one).collect(),
        _ => vec![one(a)],
    }
}

fn factors(a: AtomView) -> Factors {
    factor_views(a)
        .into_iter()
        .map(|(b, n)| (b.to_owned(), n))
        .collect()
}

fn product(f: &Factors) -> Atom {
    Atom::mul_many(f.iter().filter(|(_, n)| *n != 0).map(|(b, n)| {
        if *n == 1 {
            b.clone()
        } else {
            b.pow(Atom::num(*n))
        }
    }))
}

/// A rewrite of one product's factors; returns whether it changed them.
type Rewrite<'a> = dyn FnMut(&mut Factors) -> bool + 'a;

/// Whether a [`Rewrite`] may change a product with these factors: the
/// factors of the others are not copied out of the expression.
type Applies<'a> = dyn Fn(&[FactorView]) -> bool + 'a;

/// `a` with every product (and lone power) rewritten by `f`, innermost
/// first, or `None` where `f` changed nothing (the expression is then not
/// rebuilt: most rewrites touch few of a program's products). `f` is
/// called only on the products `applies` accepts. Function arguments
/// (sin λ, cos λ) are left alone.
fn map_products(a: AtomView, applies: &Applies, f: &mut Rewrite) -> Option<Atom> {
    match a {
        AtomView::Add(s) => {
            let mapped: Vec<Option<Atom>> = s.iter().map(|t| map_products(t, applies, f)).collect();
            if mapped.iter().all(Option::is_none) {
                return None;
            }
            // One n-way merge, not a sum rebuilt term by term.
            Some(Atom::add_many(s.iter().zip(&mapped).map(
                |(t, m)| match m {
                    Some(m) => m.as_view(),
                    None => t,
                },
            )))
        }
        AtomView::Pow(p) if root_of(a).is_some() => {
            let (base, exp) = p.get_base_exp();
            map_products(base, applies, f).map(|b| b.pow(exp.to_owned()))
        }
        AtomView::Mul(_) | AtomView::Pow(_) => {
            let views = factor_views(a);
            // Only a sum, product or power among the factors holds products
            // (most products are of symbols and numbers alone).
            let compound = views
                .iter()
                .any(|(b, _)| matches!(b, AtomView::Add(_) | AtomView::Mul(_) | AtomView::Pow(_)));
            let mapped: Vec<Option<Atom>> = if compound {
                views
                    .iter()
                    .map(|(b, _)| map_products(*b, applies, f))
                    .collect()
            } else {
                Vec::new()
            };
            let children = mapped.iter().any(Option::is_some);
            if !children && !applies(&views) {
                return None;
            }
            let mapped = mapped.into_iter().chain(std::iter::repeat_with(|| None));
            let mut fs: Factors = views
                .iter()
                .zip(mapped)
                .map(|((b, n), m)| (m.unwrap_or_else(|| b.to_owned()), *n))
                .collect();
            let changed = f(&mut fs);
            (children || changed).then(|| product(&fs))
        }
        _ => None,
    }
}

/// `a` rewritten by [`map_products`] in place; whether it changed.
fn rewrite_products(a: &mut Atom, applies: &Applies, f: &mut Rewrite) -> bool {
    match map_products(a.as_view(), applies, f) {
        Some(m) => {
            *a = m;
            true
        }
        None => false,
    }
}

/// Whether `x` is among the factors at a positive power.
fn has_view(fs: &[FactorView], x: &Atom) -> bool {
    fs.iter().any(|(b, n)| *b == x.as_view() && *n >= 1)
}

/// The factors a shared product can be made of (a symbol, or a function:
/// sin λ), numbered as they are first met, so that the pair counts are
/// keyed by two numbers rather than two atoms.
#[derive(Default)]
struct FactorIds {
    symbols: HashMap<Symbol, u32>,
    functions: HashMap<Atom, u32>,
    atoms: Vec<Atom>,
}

impl FactorIds {
    fn id(&mut self, a: AtomView) -> u32 {
        let next = self.atoms.len() as u32;
        let id = match a {
            AtomView::Var(v) => *self.symbols.entry(v.get_symbol()).or_insert(next),
            _ => *self.functions.entry(a.to_owned()).or_insert(next),
        };
        if id == next {
            self.atoms.push(a.to_owned());
        }
        id
    }

    fn atom(&self, id: u32) -> &Atom {
        &self.atoms[id as usize]
    }
}

/// Two factors by their [`FactorIds`] numbers, the first the smaller atom.
type Pair = (u32, u32);

/// How often each pair of factors occurs together in the products of one
/// expression: the factors that are a symbol or a function (sin λ), at a
/// positive power.
type ExpressionPairs = Vec<(Pair, usize)>;

fn expression_pairs(e: &Atom, ids: &mut FactorIds) -> ExpressionPairs {
    let mut pairs: Vec<Pair> = Vec::new();
    let mut present: Vec<AtomView> = Vec::new();
    visit_products(e.as_view(), &mut |fs| {
        present.clear();
        present.extend(
            fs.iter()
                .filter(|(b, n)| *n >= 1 && matches!(b, AtomView::Var(_) | AtomView::Fun(_)))
                .map(|(b, _)| *b),
        );
        present.sort();
        present.dedup();
        let numbered: Vec<u32> = present.iter().map(|f| ids.id(*f)).collect();
        for i in 0..numbered.len() {
            for j in i + 1..numbered.len() {
                pairs.push((numbered[i], numbered[j]));
            }
        }
    });
    pairs.sort_unstable();
    let mut counted: ExpressionPairs = Vec::new();
    for pair in pairs {
        match counted.last_mut() {
            Some((last, n)) if *last == pair => *n += 1,
            _ => counted.push((pair, 1)),
        }
    }
    counted
}

/// The pair counts of a whole program (the sum over its expressions), and
/// the expressions that have held each pair (some may hold it no more).
#[derive(Default)]
struct PairCounts {
    counts: HashMap<Pair, usize>,
    holders: HashMap<Pair, Vec<Expression>>,
}

impl PairCounts {
    fn add(&mut self, pairs: &ExpressionPairs, holder: Expression) {
        for (pair, n) in pairs {
            *self.counts.entry(*pair).or_insert(0) += n;
            self.holders.entry(*pair).or_default().push(holder);
        }
    }

    fn remove(&mut self, pairs: &ExpressionPairs) {
        for (pair, n) in pairs {
            if let Some(count) = self.counts.get_mut(pair) {
                *count -= n;
                if *count == 0 {
                    self.counts.remove(pair);
                }
            }
        }
    }
}

/// Every product of `a` (and lone power), as factors (views into `a`).
fn visit_products<'a>(a: AtomView<'a>, f: &mut dyn FnMut(&[FactorView<'a>])) {
    match a {
        AtomView::Add(s) => s.iter().for_each(|t| visit_products(t, f)),
        AtomView::Pow(_) if root_of(a).is_some() => {
            if let Some(base) = root_of(a) {
                visit_products(base, f);
            }
        }
        AtomView::Mul(_) | AtomView::Pow(_) => {
            let fs = factor_views(a);
            for (b, _) in &fs {
                visit_products(*b, f);
            }
            f(&fs);
        }
        _ => {}
    }
}

/// The radicand of a square root `x^(1/2)` (the only fractional power a
/// program holds; a factor of its own, whose radicand is a program too).
pub(crate) fn root_of(a: AtomView) -> Option<AtomView> {
    let AtomView::Pow(p) = a else { return None };
    let (base, exp) = p.get_base_exp();
    (i64::try_from(exp).is_err() && exp == Atom::num((1, 2)).as_view()).then_some(base)
}

/// Whether `a` holds a square root anywhere.
fn contains_root(a: AtomView) -> bool {
    if root_of(a).is_some() {
        return true;
    }
    match a {
        AtomView::Add(s) => s.iter().any(contains_root),
        AtomView::Mul(m) => m.iter().any(contains_root),
        AtomView::Pow(p) => {
            let (base, exp) = p.get_base_exp();
            contains_root(base) || contains_root(exp)
        }
        _ => false,
    }
}

/// `a` with each symbol of `by` replaced by its atom, or `None` where it
/// holds none of them (only the parts that change are rebuilt, each
/// normalized as symbolica normalizes the whole).
fn substitute(a: AtomView, by: &HashMap<Symbol, Atom>) -> Option<Atom> {
    // The parts of a node, and whether any changed.
    fn parts<'a>(
        views: impl Iterator<Item = AtomView<'a>>,
        by: &HashMap<Symbol, Atom>,
    ) -> Option<Vec<AtomOrView<'a>>> {
        let mut changed = false;
        let parts: Vec<AtomOrView> = views
            .map(|v| match substitute(v, by) {
                Some(x) => {
                    changed = true;
                    AtomOrView::Atom(x)
                }
                None => AtomOrView::View(v),
            })
            .collect();
        changed.then_some(parts)
    }
    match a {
        AtomView::Var(v) => by.get(&v.get_symbol()).cloned(),
        AtomView::Num(_) => None,
        AtomView::Add(s) => parts(s.iter(), by).map(Atom::add_many),
        AtomView::Mul(m) => parts(m.iter(), by).map(Atom::mul_many),
        AtomView::Pow(p) => {
            let (base, exp) = p.get_base_exp();
            let (b, e) = (substitute(base, by), substitute(exp, by));
            if b.is_none() && e.is_none() {
                return None;
            }
            let b = b.unwrap_or_else(|| base.to_owned());
            Some(b.pow(e.unwrap_or_else(|| exp.to_owned())))
        }
        AtomView::Fun(f) => {
            let args = parts(f.iter(), by)?;
            Some(FunctionBuilder::new(f.get_symbol()).add_args(args).finish())
        }
    }
}

/// Calls `f` on each symbol `a` holds as a variable, as often as it
/// occurs (what `get_all_symbols(false)` lists, without the list).
pub(crate) fn for_each_symbol(a: AtomView, f: &mut impl FnMut(Symbol)) {
    match a {
        AtomView::Var(v) => f(v.get_symbol()),
        AtomView::Add(s) => s.iter().for_each(|t| for_each_symbol(t, f)),
        AtomView::Mul(m) => m.iter().for_each(|x| for_each_symbol(x, f)),
        AtomView::Fun(g) => g.iter().for_each(|x| for_each_symbol(x, f)),
        AtomView::Pow(p) => {
            let (base, exp) = p.get_base_exp();
            for_each_symbol(base, f);
            for_each_symbol(exp, f);
        }
        AtomView::Num(_) => {}
    }
}

/// Adds the symbols `a` holds as variables to `out`.
fn symbols_into(a: AtomView, out: &mut HashSet<Symbol>) {
    for_each_symbol(a, &mut |s| {
        out.insert(s);
    });
}

fn var(a: &Atom) -> Option<Symbol> {
    match a.as_view() {
        AtomView::Var(v) => Some(v.get_symbol()),
        _ => None,
    }
}

impl Program {
    /// Every symbol the statements and outputs read.
    pub fn reads(&self) -> HashSet<Symbol> {
        let mut read = HashSet::default();
        for e in self.expressions() {
            symbols_into(e.as_view(), &mut read);
        }
        read
    }

    /// The name each statement's symbol is printed as.
    pub fn names(&self) -> Names {
        self.statements
            .iter()
            .map(|s| (s.symbol, s.name.clone()))
            .collect()
    }

    /// The program for `outputs`, given the quantities they are written in
    /// (`definitions`, in an order where each uses only earlier ones, with
    /// the names the code gives them). Parameters are named by
    /// `parameter_name`. Fails on a division by anything but a quantity or
    /// a parameter.
    pub fn lower(
        definitions: &[(Symbol, String, Atom)],
        outputs: &[Atom],
        parameter_name: &dyn Fn(Symbol) -> Option<String>,
    ) -> Result<Program, String> {
        Program::lower_in("", definitions, outputs, parameter_name)
    }

    /// [`Program::lower`] with the symbols it introduces in `namespace`.
    pub fn lower_in(
        namespace: &str,
        definitions: &[(Symbol, String, Atom)],
        outputs: &[Atom],
        parameter_name: &dyn Fn(Symbol) -> Option<String>,
    ) -> Result<Program, String> {
        let mut p = Program {
            namespace: namespace.to_string(),
            statements: definitions
                .iter()
                .map(|(symbol, name, value)| Statement {
                    symbol: *symbol,
                    name: name.clone(),
                    value: value.clone(),
                })
                .collect(),
            outputs: outputs.to_vec(),
            shared: Vec::new(),
        };
        use crate::tools::timing::phase;
        phase("  lowering: constants, reciprocals, quotients", || {
            phase("    constants propagated", || p.propagate_constants());
            phase("    unused statements dropped", || p.prune());
            phase("    reciprocals", || p.reciprocals(parameter_name))?;
            phase("    quotients folded", || p.fold_quotients(parameter_name));
            phase("    unused statements dropped", || p.prune());
            Ok::<_, String>(())
        })?;
        phase("  lowering: shared products", || {
            phase("    pairs shared", || p.share_products(parameter_name));
            phase("    shared pairs named", || p.name_shared());
            phase("    unused statements dropped", || p.prune());
        });
        Ok(p)
    }

    fn expressions(&self) -> impl Iterator<Item = &Atom> {
        self.statements
            .iter()
            .map(|s| &s.value)
            .chain(self.outputs.iter())
    }

    fn position(&self, sym: Symbol) -> Option<usize> {
        self.statements.iter().position(|s| s.symbol == sym)
    }

    /// Statements that are a number (the zero entries) are that number
    /// wherever they are used.
    fn propagate_constants(&mut self) {
        loop {
            let (constants, rest): (Vec<Statement>, Vec<Statement>) =
                std::mem::take(&mut self.statements)
                    .into_iter()
                    .partition(|s| matches!(s.value.as_view(), AtomView::Num(_)));
            self.statements = rest;
            if constants.is_empty() {
                return;
            }
            let by: HashMap<Symbol, Atom> =
                constants.into_iter().map(|c| (c.symbol, c.value)).collect();
            self.replace_in_all(&by);
        }
    }

    /// Every expression with each symbol of `by` replaced by its atom, the
    /// expressions that hold none of them left as they are (no rebuilding).
    fn replace_in_all(&mut self, by: &HashMap<Symbol, Atom>) {
        let values = self.statements.iter_mut().map(|s| &mut s.value);
        for e in values.chain(self.outputs.iter_mut()) {
            if let Some(replaced) = substitute(e.as_view(), by) {
                *e = replaced;
            }
        }
    }

    /// Drops the statements no output needs.
    fn prune(&mut self) {
        let mut needed: HashSet<Symbol> = HashSet::default();
        for o in &self.outputs {
            symbols_into(o.as_view(), &mut needed);
        }
        for s in self.statements.iter().rev() {
            if needed.contains(&s.symbol) {
                symbols_into(s.value.as_view(), &mut needed);
            }
        }
        self.statements.retain(|s| needed.contains(&s.symbol));
    }

    fn name_of(&self, a: &Atom, parameter_name: &dyn Fn(Symbol) -> Option<String>) -> String {
        if let Some(sym) = var(a) {
            if let Some(i) = self.position(sym) {
                return self.statements[i].name.clone();
            }
            if let Some(n) = parameter_name(sym) {
                return n;
            }
            return sym.get_stripped_name().to_lowercase();
        }
        let text = a.to_string();
        if text.contains("sin(") {
            "sin_lambda".into()
        } else if text.contains("cos(") {
            "cos_lambda".into()
        } else {
            "t".into()
        }
    }

    /// Where a statement over `deps` can go: after the last of them.
    fn insertion_point(&self, deps: &[Symbol]) -> usize {
        deps.iter()
            .filter_map(|&d| self.position(d))
            .map(|i| i + 1)
            .max()
            .unwrap_or(0)
    }

    fn unique(&self, name: String) -> String {
        let taken = |n: &str| self.statements.iter().any(|s| s.name == n);
        if !taken(&name) {
            return name;
        }
        (2..)
            .map(|k| format!("{name}_{k}"))
            .find(|n| !taken(n))
            .expect("some suffix is free")
    }

    fn insert(&mut self, at: usize, name: String, value: Atom) -> Symbol {
        let name = self.unique(name);
        let symbol = temporary(&format!("{}{name}", self.namespace));
        self.statements.insert(
            at,
            Statement {
                symbol,
                name,
                value,
            },
        );
        symbol
    }

    /// x⁻ⁿ → inv_xⁿ with inv_x = 1 / x computed once.
    fn reciprocals(
        &mut self,
        parameter_name: &dyn Fn(Symbol) -> Option<String>,
    ) -> Result<(), String> {
        let mut bases: Vec<Atom> = Vec::new();
        let mut bad = None;
        for e in self.expressions() {
            visit_products(e.as_view(), &mut |fs| {
                for (b, n) in fs {
                    if *n < 0 && !matches!(b, AtomView::Num(_)) {
                        if !matches!(b, AtomView::Var(_)) {
                            bad = Some(b.to_string());
                        } else if !bases.iter().any(|x| x.as_view() == *b) {
                            bases.push(b.to_owned());
                        }
                    }
                }
            });
        }
        if let Some(b) = bad {
            return Err(format!(
                "cannot lower a division by `{b}`: only quantities and parameters can be divided by"
            ));
        }
        // The statement that is each base's reciprocal (left as it is),
        // by the base (a symbol: checked above).
        let mut reciprocals: HashMap<Symbol, Symbol> = HashMap::default();
        for b in bases {
            let sym = var(&b).expect("checked");
            let reciprocal = b.pow(Atom::num(-1));
            // A program lowered before (a gradient's) has its reciprocals.
            let own = match self.statements.iter().find(|s| s.value == reciprocal) {
                Some(s) => s.symbol,
                None => {
                    let at = self.insertion_point(&[sym]);
                    let name = format!("inv_{}", self.name_of(&b, parameter_name));
                    self.insert(at, name, reciprocal)
                }
            };
            reciprocals.insert(sym, own);
        }
        // Every division by a base replaced in one walk of each expression
        // (a product's factors are the same whichever base goes first).
        let divides = |fs: &[FactorView]| {
            fs.iter().any(|(x, n)| {
                *n < 0 && matches!(x, AtomView::Var(v) if reciprocals.contains_key(&v.get_symbol()))
            })
        };
        let invert_all = |fs: &mut Factors, own: Option<Symbol>| {
            let mut changed = false;
            for f in fs.iter_mut() {
                if f.1 < 0
                    && let Some(inv) = var(&f.0).and_then(|b| reciprocals.get(&b))
                    && own != Some(*inv)
                {
                    *f = (Atom::var(*inv), -f.1);
                    changed = true;
                }
            }
            changed
        };
        for s in self.statements.iter_mut() {
            let own = Some(s.symbol);
            rewrite_products(&mut s.value, &divides, &mut |fs| invert_all(fs, own));
        }
        for o in &mut self.outputs {
            rewrite_products(o, &divides, &mut |fs| invert_all(fs, None));
        }
        Ok(())
    }

    /// q = N · inv_D used only as D · q: compute N instead.
    fn fold_quotients(&mut self, parameter_name: &dyn Fn(Symbol) -> Option<String>) {
        // The statements that are 1 / d, by their symbol: d.
        let reciprocal = |value: &Atom| match factor_views(value.as_view()).as_slice() {
            [(d @ AtomView::Var(_), -1)] => Some(d.to_owned()),
            _ => None,
        };
        let mut reciprocals: HashMap<Symbol, Atom> = self
            .statements
            .iter()
            .filter_map(|s| Some((s.symbol, reciprocal(&s.value)?)))
            .collect();
        let mut users = self.users();
        let mut positions = self.positions();
        let mut k = 0;
        while k < self.statements.len() {
            k += 1;
            let Some((inv, d)) = factor_views(self.statements[k - 1].value.as_view())
                .iter()
                .find_map(|(b, n)| {
                    let AtomView::Var(v) = b else { return None };
                    let d = reciprocals.get(&v.get_symbol())?;
                    (*n == 1).then(|| (b.to_owned(), d.clone()))
                })
            else {
                continue;
            };
            let s = self.statements[k - 1].clone();
            let fs = factors(s.value.as_view());
            let q = Atom::var(s.symbol);
            let with_d = |fs: &[FactorView]| has_view(fs, &q) && has_view(fs, &d);
            let mut used_with_d = false;
            for &e in users.get(&s.symbol).into_iter().flatten() {
                visit_products(self.expression(e, &positions).as_view(), &mut |fs| {
                    used_with_d |= with_d(fs);
                });
            }
            if !used_with_d {
                continue;
            }
            let numerator: Factors = fs.iter().filter(|(b, _)| *b != inv).cloned().collect();
            let d_name = self.name_of(&d, parameter_name);
            let at = k - 1;
            let numerator = product(&numerator);
            let numerator_of = reciprocal(&numerator);
            let num_symbol = self.insert(at, format!("{d_name}_{}", s.name), numerator);
            if let Some(d) = numerator_of {
                reciprocals.insert(num_symbol, d);
            }
            positions = self.positions();
            for x in self.statements[at].value.get_all_symbols(false) {
                users
                    .entry(x)
                    .or_default()
                    .push(Expression::Statement(num_symbol));
            }
            let num = Atom::var(num_symbol);
            k += 1;
            let qi = positions[&s.symbol];
            self.statements[qi].value = &num * &inv;
            // q's own definition now uses num, and so does each user of q
            // the rewrite changes (q's definition is not among them).
            let mut rewritten = vec![Expression::Statement(s.symbol)];
            for &e in users.get(&s.symbol).into_iter().flatten() {
                let changed =
                    rewrite_products(self.expression_mut(e, &positions), &with_d, &mut |fs| {
                        let mut changed = false;
                        while has(fs, &q) && has(fs, &d) {
                            take(fs, &q);
                            take(fs, &d);
                            fs.push((num.clone(), 1));
                            changed = true;
                        }
                        changed
                    });
                if changed {
                    rewritten.push(e);
                }
            }
            users.entry(num_symbol).or_default().extend(rewritten);
        }
    }

    /// Each statement's index, by its symbol.
    fn positions(&self) -> HashMap<Symbol, usize> {
        self.statements
            .iter()
            .enumerate()
            .map(|(i, s)| (s.symbol, i))
            .collect()
    }

    /// The expressions that mention each symbol, by the symbol.
    fn users(&self) -> HashMap<Symbol, Vec<Expression>> {
        let mut users: HashMap<Symbol, Vec<Expression>> = HashMap::default();
        let statements = self
            .statements
            .iter()
            .map(|s| (Expression::Statement(s.symbol), &s.value));
        let outputs = (0..).map(Expression::Output).zip(&self.outputs);
        for (e, value) in statements.chain(outputs) {
            for x in value.get_all_symbols(false) {
                users.entry(x).or_default().push(e);
            }
        }
        users
    }

    fn expression(&self, e: Expression, positions: &HashMap<Symbol, usize>) -> &Atom {
        match e {
            Expression::Statement(s) => &self.statements[positions[&s]].value,
            Expression::Output(i) => &self.outputs[i],
        }
    }

    fn expression_mut(&mut self, e: Expression, positions: &HashMap<Symbol, usize>) -> &mut Atom {
        match e {
            Expression::Statement(s) => &mut self.statements[positions[&s]].value,
            Expression::Output(i) => &mut self.outputs[i],
        }
    }

    /// The most frequent pair of factors shared by products, computed once,
    /// until no pair is shared. Each round counts every pair once and
    /// takes, most frequent first, every pair that shares no factor with
    /// one taken before it in the round (taking one changes the counts of
    /// those only).
    fn share_products(&mut self, parameter_name: &dyn Fn(Symbol) -> Option<String>) {
        // The pair counts of every expression, kept from round to round:
        // only the expressions a round rewrites are counted again.
        let mut ids = FactorIds::default();
        let mut counts = PairCounts::default();
        let mut of_statement: HashMap<Symbol, ExpressionPairs> = HashMap::default();
        for s in &self.statements {
            let pairs = expression_pairs(&s.value, &mut ids);
            counts.add(&pairs, Expression::Statement(s.symbol));
            of_statement.insert(s.symbol, pairs);
        }
        let mut of_output: Vec<ExpressionPairs> = Vec::with_capacity(self.outputs.len());
        for (i, o) in self.outputs.iter().enumerate() {
            let pairs = expression_pairs(o, &mut ids);
            counts.add(&pairs, Expression::Output(i));
            of_output.push(pairs);
        }
        loop {
            let mut ranked: Vec<(Pair, usize)> = counts
                .counts
                .iter()
                .filter(|(_, n)| **n >= 2)
                .map(|(pair, n)| (*pair, *n))
                .collect();
            if ranked.is_empty() {
                return;
            }
            // Most frequent first, ties in the order of the pairs' atoms.
            ranked.sort_by(|x, y| {
                let atoms = |(a, b): Pair| (ids.atom(a), ids.atom(b));
                y.1.cmp(&x.1).then_with(|| atoms(x.0).cmp(&atoms(y.0)))
            });
            let mut used: HashSet<u32> = HashSet::default();
            let mut round: Vec<(Atom, Atom, Atom)> = Vec::new();
            let mut taken: HashSet<Pair> = HashSet::default();
            for ((a, b), _) in ranked {
                if used.contains(&a) || used.contains(&b) {
                    continue;
                }
                used.insert(a);
                used.insert(b);
                taken.insert((a, b));
                let (a, b) = (ids.atom(a).clone(), ids.atom(b).clone());
                let (na, nb) = (
                    self.name_of(&a, parameter_name),
                    self.name_of(&b, parameter_name),
                );
                let name = match (na.strip_prefix("inv_"), nb.strip_prefix("inv_")) {
                    (None, Some(den)) => format!("{na}_over_{den}"),
                    (Some(den), None) => format!("{nb}_over_{den}"),
                    _ => format!("{na}_{nb}"),
                };
                let deps: Vec<Symbol> = [&a, &b]
                    .iter()
                    .flat_map(|x| x.get_all_symbols(false))
                    .collect();
                let at = self.insertion_point(&deps);
                let value = &a * &b;
                let pairs = expression_pairs(&value, &mut ids);
                let t = self.insert(at, name, value);
                counts.add(&pairs, Expression::Statement(t));
                of_statement.insert(t, pairs);
                self.shared.push(t);
                round.push((a, b, Atom::var(t)));
            }
            let temporaries: HashSet<Symbol> =
                round.iter().filter_map(|(_, _, t)| var(t)).collect();
            let shares = |fs: &[FactorView]| {
                round
                    .iter()
                    .any(|(a, b, _)| has_view(fs, a) && has_view(fs, b))
            };
            let mut pair = |fs: &mut Factors| {
                let mut changed = false;
                for (a, b, t) in &round {
                    while has(fs, a) && has(fs, b) {
                        take(fs, a);
                        take(fs, b);
                        fs.push((t.clone(), 1));
                        changed = true;
                    }
                }
                changed
            };
            // Only an expression that holds one of the round's pairs can
            // change: the holders of the pairs say which may, and their
            // kept counts which do, without walking the others.
            let holds = |pairs: &ExpressionPairs| pairs.iter().any(|(p, _)| taken.contains(p));
            let mut statements: HashSet<Symbol> = HashSet::default();
            let mut outputs: Vec<usize> = Vec::new();
            for p in &taken {
                for e in counts.holders.get(p).into_iter().flatten() {
                    match *e {
                        Expression::Statement(s) => {
                            statements.insert(s);
                        }
                        Expression::Output(i) => outputs.push(i),
                    }
                }
            }
            outputs.sort_unstable();
            outputs.dedup();
            for s in self.statements.iter_mut() {
                if statements.contains(&s.symbol)
                    && !temporaries.contains(&s.symbol)
                    && of_statement.get(&s.symbol).is_none_or(&holds)
                    && rewrite_products(&mut s.value, &shares, &mut pair)
                {
                    let pairs = expression_pairs(&s.value, &mut ids);
                    counts.add(&pairs, Expression::Statement(s.symbol));
                    if let Some(old) = of_statement.insert(s.symbol, pairs) {
                        counts.remove(&old);
                    }
                }
            }
            for i in outputs {
                let (o, old) = (&mut self.outputs[i], &mut of_output[i]);
                if holds(old) && rewrite_products(o, &shares, &mut pair) {
                    let pairs = expression_pairs(o, &mut ids);
                    counts.add(&pairs, Expression::Output(i));
                    counts.remove(&std::mem::replace(old, pairs));
                }
            }
        }
    }

    /// A quantity that is exactly a shared product (μ = c · cos_lambda_over_w
    /// would be `mu = c_cos_lambda_over_w`) is that product, under its own
    /// name.
    fn name_shared(&mut self) {
        // (the shared product, the quantity that is exactly it)
        let mut renames: Vec<(Symbol, Symbol)> = Vec::new();
        let shared: HashSet<Symbol> = self.shared.iter().copied().collect();
        let present: HashSet<Symbol> = self.statements.iter().map(|s| s.symbol).collect();
        let mut renamed: HashSet<Symbol> = HashSet::default();
        for s in &self.statements {
            if let Some(t) = var(&s.value)
                && shared.contains(&t)
                && present.contains(&t)
                && renamed.insert(t)
            {
                renames.push((t, s.symbol));
            }
        }
        if renames.is_empty() {
            return;
        }
        for &(t, named) in &renames {
            let at = self.position(named).expect("a statement");
            let statement = self.statements.remove(at);
            let ti = self.position(t).expect("a statement");
            let value = self.statements[ti].value.clone();
            self.statements[ti] = Statement { value, ..statement };
        }
        let by: HashMap<Symbol, Atom> = renames
            .iter()
            .map(|(t, named)| (*t, Atom::var(*named)))
            .collect();
        self.replace_in_all(&by);
    }

    /// The program of the derivatives of every output with respect to each
    /// of `wrt` (parameters), by the chain rule through the statements
    /// (forward mode, symbolically): its outputs are ∂output/∂p for each p
    /// of `wrt` in turn, each the length of [`Program::outputs`]. Every
    /// derivative of a statement that is not zero becomes a statement
    /// `d_{name}_d_{p}`; the result is lowered again like a program.
    pub fn gradient(
        &self,
        wrt: &[(Symbol, String)],
        parameter_name: &dyn Fn(Symbol) -> Option<String>,
    ) -> Result<Program, String> {
        let directions: Vec<Direction> = wrt
            .iter()
            .map(|(p, name)| Direction {
                name: name.clone(),
                seeds: vec![(*p, Atom::num(1))],
            })
            .collect();
        let all: Vec<usize> = (0..self.outputs.len()).collect();
        let (definitions, derivatives) = self.differentiate(&all, &directions, "")?;
        let outputs: Vec<Atom> = derivatives.into_iter().flatten().collect();
        Program::lower(&definitions, &outputs, parameter_name)
    }

    /// The derivatives of the outputs numbered `of` along each of
    /// `directions`, by the chain rule through the statements (forward
    /// mode, symbolically): the statements, with every derivative of one
    /// that is not zero as a statement `d_{name}_d_{direction}` after
    /// them, and for each direction the derivatives of `of`'s outputs. A
    /// square root's derivative is its radicand's over twice the root
    /// (d√x = dx / (2 √x)), a quotient by the root the lowering shares.
    /// Fails where a root is not a statement of its own. The derivatives'
    /// symbols are in `namespace`.
    pub fn differentiate(
        &self,
        of: &[usize],
        directions: &[Direction],
        namespace: &str,
    ) -> Result<Derivatives, String> {
        let mut definitions: Vec<(Symbol, String, Atom)> = self
            .statements
            .iter()
            .map(|s| (s.symbol, s.name.clone(), s.value.clone()))
            .collect();
        let statements: HashSet<Symbol> = self.statements.iter().map(|s| s.symbol).collect();
        let seeds: HashSet<Symbol> = directions
            .iter()
            .flat_map(|d| d.seeds.iter().map(|(x, _)| *x))
            .collect();
        // The partial derivatives of each expression with respect to the
        // statements and seeds it uses, once for every direction.
        let partials = |e: &Atom| -> Result<Vec<(Symbol, Atom)>, String> {
            if contains_root(e.as_view()) {
                return Err(format!(
                    "a square root inside `{e}`: only a statement that is one root can be differentiated"
                ));
            }
            let mut used: Vec<Symbol> = e
                .get_all_symbols(false)
                .into_iter()
                .filter(|x| statements.contains(x) || seeds.contains(x))
                .collect();
            used.sort_by_cached_key(|x| x.get_name().to_string());
            Ok(used.into_iter().map(|x| (x, e.derivative(x))).collect())
        };
        let statement_partials = self
            .statements
            .iter()
            .map(|s| match root_of(s.value.as_view()) {
                Some(radicand) => partials(&radicand.to_owned()),
                None => partials(&s.value),
            })
            .collect::<Result<Vec<_>, String>>()?;
        let output_partials = of
            .iter()
            .map(|&i| partials(&self.outputs[i]))
            .collect::<Result<Vec<_>, String>>()?;
        let mut derivatives = Vec::new();
        for direction in directions {
            // d[statement or seed] = its derivative, where not zero.
            let mut d: HashMap<Symbol, Atom> = direction.seeds.iter().cloned().collect();
            // One n-way merge of the terms, not a sum rebuilt term by term.
            let chain = |partials: &[(Symbol, Atom)], d: &HashMap<Symbol, Atom>| -> Atom {
                let mut terms: Vec<Atom> = partials
                    .iter()
                    .filter_map(|(t, de_dt)| Some(de_dt * d.get(t)?))
                    .collect();
                match terms.len() {
                    0 => Atom::num(0),
                    1 => terms.pop().expect("one term"),
                    _ => Atom::add_many(&terms),
                }
            };
            for (s, partials) in self.statements.iter().zip(&statement_partials) {
                let mut value = chain(partials, &d);
                if value.is_zero() {
                    continue;
                }
                if root_of(s.value.as_view()).is_some() {
                    value = value * Atom::var(s.symbol).pow(Atom::num(-1)) / Atom::num(2);
                }
                let name = format!("d_{}_d_{}", s.name, direction.name);
                let symbol = temporary(&format!("{namespace}{name}"));
                definitions.push((symbol, name, value));
                d.insert(s.symbol, Atom::var(symbol));
            }
            derivatives.push(
                output_partials
                    .iter()
                    .map(|partials| chain(partials, &d))
                    .collect(),
            );
        }
        Ok((definitions, derivatives))
    }

    /// The outputs with the input symbols of `values` given those values,
    /// statement by statement (each expanded once its inputs are in).
    pub fn evaluated(&self, values: &std::collections::HashMap<Symbol, Atom>) -> Vec<Atom> {
        let mut values = values.clone();
        let substituted = |e: &Atom, values: &std::collections::HashMap<Symbol, Atom>| -> Atom {
            let reps: Vec<Replacement> = e
                .get_all_symbols(false)
                .into_iter()
                .filter_map(|x| {
                    values
                        .get(&x)
                        .map(|v| Replacement::new(Atom::var(x).to_pattern(), v.to_pattern()))
                })
                .collect();
            if reps.is_empty() {
                e.clone()
            } else {
                e.replace_multiple(&reps).expand()
            }
        };
        for s in &self.statements {
            let value = substituted(&s.value, &values);
            values.insert(s.symbol, value);
        }
        self.outputs
            .iter()
            .map(|o| substituted(o, &values))
            .collect()
    }

    /// The program whose outputs are those numbered `of`, on the same
    /// statements (not pruned: lowering it again prunes).
    pub fn select(&self, of: &[usize]) -> Program {
        Program {
            statements: self.statements.clone(),
            outputs: of.iter().map(|&i| self.outputs[i].clone()).collect(),
            shared: Vec::new(),
            namespace: self.namespace.clone(),
        }
    }

    /// The program of the outputs numbered `of` alone: the same
    /// statements, those they do not need dropped (each statement kept
    /// as it is, so it computes what it computes in `self`).
    pub fn pruned(&self, of: &[usize]) -> Program {
        let mut p = self.select(of);
        p.prune();
        p
    }

    /// The outputs with every statement substituted: over the parameters
    /// and sin λ, cos λ alone.
    pub fn inlined(&self) -> Vec<Atom> {
        let values = InParameters::new(self.statements.iter().map(|s| (s.symbol, &s.value)));
        self.outputs.iter().map(|o| values.of(o)).collect()
    }

    /// The operations of every statement and output.
    pub fn operations(&self) -> Operations {
        let mut ops = Operations::default();
        for e in self.expressions() {
            count(e.as_view(), &mut ops);
        }
        ops
    }
}

fn has(fs: &Factors, x: &Atom) -> bool {
    fs.iter().any(|(b, n)| b == x && *n >= 1)
}

fn take(fs: &mut Factors, x: &Atom) {
    if let Some(f) = fs.iter_mut().find(|(b, n)| b == x && *n >= 1) {
        f.1 -= 1;
    }
    fs.retain(|(_, n)| *n != 0);
}

/// Whether a number prints with a minus sign.
fn negative(a: AtomView) -> bool {
    match a {
        AtomView::Num(_) => match Rational::try_from(a) {
            Ok(r) => r.is_negative(),
            Err(_) => a.to_string().starts_with('-'),
        },
        AtomView::Mul(m) => m
            .iter()
            .any(|f| matches!(f, AtomView::Num(_)) && negative(f)),
        _ => false,
    }
}

/// The operations the printer spells for `a` (see `expr::print`): a sum
/// of n terms is n − 1 additions or subtractions (and one negation when
/// every term is negative), a product of n factors n − 1 multiplications
/// (a coefficient ±1 is no factor), xⁿ is n − 1 multiplications, x⁻¹ a
/// division.
fn count(a: AtomView, ops: &mut Operations) {
    match a {
        AtomView::Add(s) => {
            let terms: Vec<AtomView> = s.iter().collect();
            ops.adds += terms.len() - 1;
            if terms.iter().all(|t| negative(*t)) {
                ops.negations += 1;
            }
            for t in terms {
                count_term(t, ops);
            }
        }
        _ => {
            if negative(a) {
                ops.negations += 1;
            }
            count_term(a, ops);
        }
    }
}

fn count_term(a: AtomView, ops: &mut Operations) {
    if let Some(base) = root_of(a) {
        ops.roots += 1;
        count(base, ops);
        return;
    }
    match a {
        AtomView::Add(_) => count(a, ops),
        AtomView::Mul(_) | AtomView::Pow(_) => {
            let mut n = 0usize;
            for (b, e) in &factor_views(a) {
                if let AtomView::Num(_) = b {
                    let unit = Rational::try_from(*b).is_ok_and(|r| r.abs().is_one());
                    if !unit {
                        n += 1;
                    }
                    continue;
                }
                match e {
                    e if *e > 0 => {
                        n += 1;
                        ops.multiplies += (*e - 1) as usize;
                    }
                    -1 => {
                        ops.divides += 1;
                    }
                    e => {
                        ops.divides += 1;
                        ops.multiplies += (-*e - 1) as usize;
                    }
                }
                count(*b, ops);
            }
            ops.multiplies += n.saturating_sub(1);
        }
        _ => {}
    }
}
