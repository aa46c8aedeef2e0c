//! rustfmt's layout of the generated straight-line statements, written by
//! hand for the shapes they take: `let name = expr;` where `expr` is built
//! of `+ - * /`, unary minus, parentheses, names, literals and short calls,
//! method calls and indexing; and `let [a, b, …] = shared;` with too many
//! names for a line.
//!
//! Most of a generated Rust file is such statements (4,800 of them in
//! `nonlinear.rs`), and running rustfmt over them was most of the CPU time
//! of regeneration. The formatter (`emit::format`) has them laid out here
//! and leaves the rest of the file to rustfmt.
//!
//! The functions below follow rustfmt's own (`pairs.rs`:
//! `rewrite_all_pairs`, `rewrite_pairs_one_line`,
//! `rewrite_pairs_multiline`, `rewrite_pair`; `expr.rs`: `rewrite_paren`,
//! `rewrite_unary_prefix`, `rewrite_assign_rhs_expr`, `choose_rhs`,
//! `prefer_next_line`; `shape.rs`: `Shape`), with the default
//! configuration: width 100, block indent of 4, operators at the front of
//! continuation lines. Where the layout depends on code this does not
//! reproduce (a call or method chain that does not fit on its line,
//! spacing that rustfmt would change), the answer is [`Unsupported`] and
//! the statement stays for rustfmt, so a statement is never laid out
//! differently from rustfmt. The tests check that on random statements
//! against rustfmt itself, and `cargo fmt --check` and the freshness test
//! check it on every committed file.

/// rustfmt's `max_width`.
const MAX_WIDTH: usize = 100;
/// rustfmt's `tab_spaces`.
const TAB: usize = 4;
/// rustfmt's `chain_width` and `fn_call_width`: a call or chain longer
/// than this may be broken even where it fits.
const SHORT: usize = 60;

/// The statement's layout depends on rules not reproduced here; rustfmt
/// lays it out instead.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Unsupported;

/// A layout, `None` where rustfmt's rewrite fails (does not fit the shape).
type Laid = Result<Option<String>, Unsupported>;

/// An expression as rustfmt sees it: its text on one line (a slice of
/// the statement, written as rustfmt writes it) and its structure.
#[derive(Debug)]
pub struct Node<'a> {
    text: &'a str,
    kind: Kind<'a>,
}

#[derive(Debug)]
enum Kind<'a> {
    /// A name or a literal: it fits, on one line, or fails.
    Atom,
    /// A short call, method call, field or index: on one line where it
    /// fits, else not laid out here.
    Postfix,
    Neg(Box<Node<'a>>),
    Paren(Box<Node<'a>>),
    Binary(&'static str, Box<Node<'a>>, Box<Node<'a>>),
}

/// rustfmt's `Shape` (its `Indent` is `block` and `alignment`).
#[derive(Debug, Clone, Copy)]
struct Shape {
    width: usize,
    block: usize,
    alignment: usize,
    offset: usize,
}

impl Shape {
    /// `Shape::indented`.
    fn indented(block: usize, alignment: usize) -> Shape {
        Shape {
            width: MAX_WIDTH.saturating_sub(block + alignment),
            block,
            alignment,
            offset: alignment,
        }
    }

    fn with_max_width(self) -> Shape {
        Shape {
            width: MAX_WIDTH.saturating_sub(self.block + self.alignment),
            ..self
        }
    }

    fn block_indent(self, delta: usize) -> Shape {
        if self.alignment == 0 {
            Shape {
                block: self.block + delta,
                alignment: 0,
                offset: 0,
                ..self
            }
        } else {
            Shape {
                alignment: self.alignment + delta,
                offset: self.alignment + delta,
                ..self
            }
        }
    }

    fn block(self) -> Shape {
        Shape {
            alignment: 0,
            ..self
        }
    }

    fn sub_width(self, delta: usize) -> Option<Shape> {
        Some(Shape {
            width: self.width.checked_sub(delta)?,
            ..self
        })
    }

    fn offset_left(self, delta: usize) -> Option<Shape> {
        Shape {
            offset: self.offset + delta,
            ..self
        }
        .sub_width(delta)
    }

    fn used_width(self) -> usize {
        self.block + self.offset
    }

    fn rhs_overhead(self) -> usize {
        MAX_WIDTH.saturating_sub(self.used_width() + self.width)
    }

    /// `Shape::to_string_with_newline`: the indent at the offset.
    fn newline(self) -> String {
        format!("\n{}", " ".repeat(self.block + self.offset))
    }

    /// `Indent::to_string_with_newline` of the shape's indent.
    fn indent_newline(self) -> String {
        format!("\n{}", " ".repeat(self.block + self.alignment))
    }
}

/// `expr` parsed, if it is of the expressions laid out here, written as
/// rustfmt writes it on one line.
pub fn parse(expr: &str) -> Result<Node<'_>, Unsupported> {
    let tokens = tokens(expr)?;
    let mut parser = Parser {
        text: expr,
        tokens,
        at: 0,
        binary: Vec::new(),
    };
    let node = parser.sum()?;
    if parser.at != parser.tokens.len() || !parser.spaced_as_rustfmt() {
        return Err(Unsupported);
    }
    Ok(node)
}

/// A line of generated Rust that is laid out here.
#[derive(Debug)]
pub enum Line<'a> {
    /// `let name = expr;`.
    Let { name: &'a str, expr: Node<'a> },
    /// `let [a, b, …] = rhs;` with names (or `_`) too many for one line:
    /// one per line.
    Pattern { items: Vec<&'a str>, rhs: &'a str },
}

impl<'a> Line<'a> {
    /// `line` as one of the statements laid out here, if it is one.
    pub fn parse(line: &'a str) -> Option<Line<'a>> {
        let rest = line.trim_start().strip_prefix("let ")?.strip_suffix(';')?;
        let (lhs, rhs) = rest.split_once(" = ")?;
        if let Some(items) = lhs.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            return pattern(items, rhs);
        }
        if !is_name(lhs) || lhs == "mut" {
            return None;
        }
        let expr = parse(rhs).ok()?;
        Some(Line::Let { name: lhs, expr })
    }

    /// The statement laid out as rustfmt does at `indent` spaces, each
    /// line ending in a newline, or [`Unsupported`].
    pub fn lay_out(&self, indent: usize) -> Result<String, Unsupported> {
        match self {
            Line::Let { name, expr } => Ok(format!("{}\n", statement(indent, name, expr)?)),
            Line::Pattern { items, rhs } => {
                let pad = " ".repeat(indent);
                let mut out = format!("{pad}let [\n");
                for item in items {
                    out += &format!("{pad}    {item},\n");
                }
                out += &format!("{pad}] = {rhs};\n");
                Ok(out)
            }
        }
    }

    /// The statement on one line, unindented.
    pub fn source(&self) -> String {
        match self {
            Line::Let { name, expr } => format!("let {name} = {};", expr.text),
            Line::Pattern { items, rhs } => format!("let [{}] = {rhs};", items.join(", ")),
        }
    }
}

/// Whether `s` is an identifier (or `_`).
fn is_name(s: &str) -> bool {
    !s.is_empty()
        && s.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_')
        && !s.as_bytes()[0].is_ascii_digit()
}

/// `let [items] = rhs;` as a [`Line::Pattern`]: only where rustfmt
/// certainly puts one item on each line, the items being too wide for any
/// line (so neither on one line nor within `array_width`) and one of them
/// longer than `short_array_element_width_threshold` (so not several to a
/// line), and the right-hand side a short name, dereferenced or not.
fn pattern<'a>(items: &'a str, rhs: &'a str) -> Option<Line<'a>> {
    let items: Vec<&str> = items.split(", ").collect();
    let simple = items.iter().all(|i| is_name(i));
    let long = items.iter().any(|i| i.len() > 10);
    let wide = items.iter().map(|i| i.len() + 2).sum::<usize>() > MAX_WIDTH;
    let short_rhs = rhs.len() <= 20 && is_name(rhs.strip_prefix('*').unwrap_or(rhs));
    (simple && long && wide && short_rhs).then_some(Line::Pattern { items, rhs })
}

/// `let name = expr;` laid out as rustfmt does at `indent` spaces (no
/// newline at the end), or [`Unsupported`].
fn statement(indent: usize, name: &str, expr: &Node) -> Result<String, Unsupported> {
    let lhs = format!("let {name} =");
    let pad = " ".repeat(indent);
    // `{pad}{lhs} {expr};` fits on one line.
    if indent + lhs.len() + expr.text.len() + 2 <= MAX_WIDTH {
        return Ok(format!("{pad}{lhs} {};", expr.text));
    }
    // The statement's shape, less the `;`.
    let shape = Shape::indented(indent, 0).sub_width(1).ok_or(Unsupported)?;
    let orig_shape = shape.offset_left(lhs.len() + 1).unwrap_or(Shape {
        width: 0,
        offset: shape.offset + lhs.len() + 1,
        ..shape
    });
    let rhs = choose_rhs(expr, orig_shape)?.ok_or(Unsupported)?;
    Ok(format!("{pad}{lhs}{rhs};"))
}

/// rustfmt's `choose_rhs`, with the `Default` tactic.
fn choose_rhs(node: &Node, shape: Shape) -> Laid {
    let orig = rewrite(node, shape)?;
    if let Some(o) = &orig
        && !o.contains('\n')
        && o.len() <= shape.width
    {
        return Ok(Some(format!(" {o}")));
    }
    // The expression on the next line, one block in.
    let next_line = Shape::indented(shape.block + TAB, shape.alignment);
    let Some(next_shape) = next_line.sub_width(shape.rhs_overhead()) else {
        return Err(Unsupported);
    };
    let new = rewrite(node, next_shape)?;
    let new_indent = next_line.indent_newline();
    Ok(match (orig, new) {
        (Some(o), Some(n)) if !fits(&n, next_shape) => Some(format!(" {o}")),
        (Some(o), Some(n)) if prefer_next_line(&o, &n) => Some(format!("{new_indent}{n}")),
        (None, Some(n)) => Some(format!("{new_indent}{n}")),
        (None, None) => None,
        (Some(o), _) => Some(format!(" {o}")),
    })
}

/// rustfmt's `prefer_next_line` (the bracket cases cannot arise here).
fn prefer_next_line(orig: &str, next: &str) -> bool {
    !next.contains('\n') || newlines(orig) > newlines(next) + 1
}

fn newlines(s: &str) -> usize {
    s.bytes().filter(|&b| b == b'\n').count()
}

fn first_line_width(s: &str) -> usize {
    s.split('\n').next().map_or(0, str::len)
}

fn last_line_width(s: &str) -> usize {
    s.rsplit('\n').next().map_or(0, str::len)
}

fn trimmed_last_line_width(s: &str) -> usize {
    s.rsplit('\n').next().map_or(0, |l| l.trim().len())
}

/// rustfmt's `filtered_str_fits` (the text holds no comments).
fn fits(s: &str, shape: Shape) -> bool {
    if s.is_empty() {
        return true;
    }
    if first_line_width(s) > shape.width {
        return false;
    }
    if !s.contains('\n') {
        return true;
    }
    if s.split('\n').skip(1).any(|l| l.len() > MAX_WIDTH) {
        return false;
    }
    last_line_width(s) <= shape.used_width() + shape.width
}

/// rustfmt's `format_expr` for the nodes here. Whatever fits on one
/// line is laid out on one line (each of rustfmt's rewrites tries that
/// first, and every part then fits its own shape).
fn rewrite(node: &Node, shape: Shape) -> Laid {
    if node.text.len() <= shape.width {
        return Ok(Some(node.text.to_string()));
    }
    match &node.kind {
        Kind::Atom => Ok(None),
        Kind::Postfix => Err(Unsupported),
        Kind::Neg(inner) => {
            let Some(s) = shape.offset_left(1) else {
                return Ok(None);
            };
            Ok(rewrite(inner, s)?.map(|r| format!("-{r}")))
        }
        Kind::Paren(inner) => {
            let Some(s) = shape.offset_left(1).and_then(|s| s.sub_width(1)) else {
                return Ok(None);
            };
            Ok(rewrite(inner, s)?.map(|r| format!("({r})")))
        }
        Kind::Binary(op, lhs, rhs) => match all_pairs(node, shape)? {
            Some(laid) => Ok(Some(laid)),
            None => pair(lhs, rhs, op, shape),
        },
    }
}

/// rustfmt's `rewrite_all_pairs`: the chain of one operator flattened,
/// tried on one line, else one operand per line.
fn all_pairs(node: &Node, shape: Shape) -> Laid {
    let Kind::Binary(top, _, _) = node.kind else {
        return Ok(None);
    };
    // In order: the operands of the chain of `top` and the operators.
    let mut operands = Vec::new();
    let mut stack = Vec::new();
    let mut at = node;
    loop {
        match &at.kind {
            Kind::Binary(op, lhs, _) if *op == top => {
                stack.push(at);
                at = lhs;
            }
            _ => {
                operands.push(at);
                match stack.pop().map(|n| &n.kind) {
                    Some(Kind::Binary(_, _, rhs)) => at = rhs,
                    _ => break,
                }
            }
        }
    }
    let sep = top.len();
    let nested = shape
        .block_indent(TAB)
        .with_max_width()
        .sub_width(shape.rhs_overhead());
    let mut laid = Vec::with_capacity(operands.len());
    for (i, operand) in operands.iter().enumerate() {
        let rw = if i == 0 {
            rewrite(operand, shape)?
        } else {
            match nested.and_then(|n| n.offset_left(sep + 1)) {
                Some(default) => rewrite(operand, default)?,
                None => None,
            }
        };
        laid.push(rw);
    }
    if let Some(one) = pairs_one_line(&operands, &laid, top, shape)? {
        return Ok(Some(one));
    }
    let Some(nested) = nested else {
        return Ok(None);
    };
    pairs_multiline(&operands, &laid, top, shape, nested)
}

/// rustfmt's `rewrite_pairs_one_line`.
fn pairs_one_line(operands: &[&Node], laid: &[Option<String>], op: &str, shape: Shape) -> Laid {
    let mut result = String::new();
    for rw in &laid[..laid.len() - 1] {
        let Some(rw) = rw else {
            return Ok(None);
        };
        if rw.contains('\n') || result.len() > shape.width {
            return Ok(None);
        }
        result.push_str(rw);
        result.push(' ');
        result.push_str(op);
        result.push(' ');
    }
    let prefix_len = result.len();
    let Some(last_shape) = shape.block().offset_left(last_line_width(&result)) else {
        return Ok(None);
    };
    let last = operands[operands.len() - 1];
    let last = if prefix_len > TAB {
        // A layout over lines would be refused below: only the one line
        // counts, and it is the expression as written.
        (last.text.len() <= last_shape.width).then(|| last.text.to_string())
    } else {
        rewrite(last, last_shape)?
    };
    let Some(last) = last else {
        return Ok(None);
    };
    result.push_str(&last);
    if first_line_width(&result) > shape.width {
        return Ok(None);
    }
    if result.contains('\n') && (last.starts_with('(') || prefix_len > TAB) {
        return Ok(None);
    }
    Ok(fits(&result, shape).then_some(result))
}

/// rustfmt's `rewrite_pairs_multiline`.
fn pairs_multiline(
    operands: &[&Node],
    laid: &[Option<String>],
    op: &str,
    shape: Shape,
    nested: Shape,
) -> Laid {
    let indent = nested.newline();
    let Some(first) = &laid[0] else {
        return Ok(None);
    };
    let mut result = first.clone();
    for (operand, rw) in operands[1..].iter().zip(&laid[1..]) {
        let offset = if result.contains('\n') {
            0
        } else {
            shape.used_width()
        };
        if last_line_width(&result) + offset <= nested.used_width()
            && let Some(line) = shape.offset_left(op.len() + 2 + trimmed_last_line_width(&result))
            && let Some(snug) = rewrite(operand, line)?
        {
            // Kept on the line, so that the line is not an orphan.
            result.push(' ');
            result.push_str(op);
            result.push(' ');
            result.push_str(&snug);
            continue;
        }
        let Some(rw) = rw else {
            return Ok(None);
        };
        result.push_str(&indent);
        result.push_str(op);
        result.push(' ');
        result.push_str(rw);
    }
    Ok(Some(result))
}

/// rustfmt's `rewrite_pair`, the operator at the front of the next line.
fn pair(lhs: &Node, rhs: &Node, op: &str, shape: Shape) -> Laid {
    let lhs_shape = Shape {
        width: MAX_WIDTH.saturating_sub(shape.used_width()),
        ..shape
    };
    let Some(left) = rewrite(lhs, lhs_shape)? else {
        return Ok(None);
    };
    let infix = format!(" {op} ");
    if let Some(s) = shape.offset_left(last_line_width(&left) + infix.len())
        && let Some(right) = rewrite(rhs, s)?
    {
        let same_line = left.len() <= TAB;
        if !right.contains('\n') || same_line {
            let one_line = last_line_width(&left) + infix.len() + first_line_width(&right);
            if one_line <= shape.width {
                return Ok(Some(format!("{left}{infix}{right}")));
            }
        }
    }
    let infix = format!("{op} ");
    let Some(rhs_shape) = Shape::indented(shape.block + TAB, shape.alignment)
        .sub_width(shape.rhs_overhead())
        .and_then(|s| s.offset_left(infix.len()))
    else {
        return Ok(None);
    };
    let Some(right) = rewrite(rhs, rhs_shape)? else {
        return Ok(None);
    };
    Ok(Some(format!(
        "{left}{}{infix}{right}",
        rhs_shape.indent_newline()
    )))
}

/// A token: its kind and where it is in the expression.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Token {
    /// `w` for a name, a path (`T::from`) or a number, else the punctuation.
    kind: u8,
    start: usize,
    end: usize,
}

fn tokens(text: &str) -> Result<Vec<Token>, Unsupported> {
    let mut out = Vec::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c == b' ' {
            i += 1;
        } else if c.is_ascii_alphanumeric() || c == b'_' {
            let start = i;
            let number = c.is_ascii_digit();
            while i < bytes.len() {
                let b = bytes[i];
                let word = b.is_ascii_alphanumeric() || b == b'_';
                let path = !number && b == b':' && bytes.get(i + 1) == Some(&b':');
                let fraction =
                    number && b == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit);
                let exponent =
                    number && (b == b'-' || b == b'+') && matches!(bytes[i - 1], b'e' | b'E');
                if path {
                    i += 2;
                } else if word || fraction || exponent {
                    i += 1;
                } else {
                    break;
                }
            }
            let word = &text[start..i];
            if word == "as" || word.ends_with(':') {
                return Err(Unsupported);
            }
            out.push(Token {
                kind: b'w',
                start,
                end: i,
            });
        } else if b"+-*/()[].,".contains(&c) {
            out.push(Token {
                kind: c,
                start: i,
                end: i + 1,
            });
            i += 1;
        } else {
            return Err(Unsupported);
        }
    }
    Ok(out)
}

/// A call, method call, field or index: only a short one, which rustfmt
/// keeps on one line wherever it fits.
fn postfix(text: &str) -> Result<Node<'_>, Unsupported> {
    if text.len() <= SHORT {
        Ok(Node {
            text,
            kind: Kind::Postfix,
        })
    } else {
        Err(Unsupported)
    }
}

/// A recursive-descent parser with Rust's precedence and associativity.
struct Parser<'a> {
    text: &'a str,
    tokens: Vec<Token>,
    at: usize,
    /// The tokens that are binary operators.
    binary: Vec<usize>,
}

impl<'a> Parser<'a> {
    fn peek(&self) -> Option<u8> {
        self.tokens.get(self.at).map(|t| t.kind)
    }

    fn eat(&mut self, c: u8) -> bool {
        if self.peek() == Some(c) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    /// The text from the start of token `from` to the end of the last
    /// token taken.
    fn since(&self, from: usize) -> &'a str {
        &self.text[self.tokens[from].start..self.tokens[self.at - 1].end]
    }

    /// Whether there is one space on each side of each binary operator and
    /// after each comma, and none anywhere else, as rustfmt writes it.
    fn spaced_as_rustfmt(&self) -> bool {
        let (Some(first), Some(last)) = (self.tokens.first(), self.tokens.last()) else {
            return false;
        };
        if first.start != 0 || last.end != self.text.len() {
            return false;
        }
        let mut binary = self.binary.iter().peekable();
        let mut operator_before = false;
        for (i, pair) in self.tokens.windows(2).enumerate() {
            let operator = binary.next_if_eq(&&(i + 1)).is_some();
            let gap = &self.text[pair[0].end..pair[1].start];
            let wanted = if operator || operator_before || pair[0].kind == b',' {
                " "
            } else {
                ""
            };
            if gap != wanted {
                return false;
            }
            operator_before = operator;
        }
        true
    }

    fn binary(
        &mut self,
        ops: [u8; 2],
        operand: fn(&mut Self) -> Result<Node<'a>, Unsupported>,
    ) -> Result<Node<'a>, Unsupported> {
        let from = self.at;
        let mut node = operand(self)?;
        loop {
            let op = match self.peek() {
                Some(c) if c == ops[0] || c == ops[1] => c,
                _ => return Ok(node),
            };
            self.binary.push(self.at);
            self.at += 1;
            let rhs = operand(self)?;
            let op = match op {
                b'+' => "+",
                b'-' => "-",
                b'*' => "*",
                _ => "/",
            };
            node = Node {
                text: self.since(from),
                kind: Kind::Binary(op, Box::new(node), Box::new(rhs)),
            };
        }
    }

    fn sum(&mut self) -> Result<Node<'a>, Unsupported> {
        self.binary([b'+', b'-'], Self::product)
    }

    fn product(&mut self) -> Result<Node<'a>, Unsupported> {
        self.binary([b'*', b'/'], Self::unary)
    }

    fn unary(&mut self) -> Result<Node<'a>, Unsupported> {
        let from = self.at;
        if self.eat(b'-') {
            let inner = self.unary()?;
            return Ok(Node {
                text: self.since(from),
                kind: Kind::Neg(Box::new(inner)),
            });
        }
        self.postfix()
    }

    fn postfix(&mut self) -> Result<Node<'a>, Unsupported> {
        let from = self.at;
        let mut node = self.primary()?;
        loop {
            if self.eat(b'.') {
                if !self.eat(b'w') {
                    return Err(Unsupported);
                }
                if self.eat(b'(') {
                    self.arguments()?;
                }
            } else if self.eat(b'[') {
                self.sum()?;
                if !self.eat(b']') {
                    return Err(Unsupported);
                }
            } else if self.eat(b'(') {
                self.arguments()?;
            } else {
                return Ok(node);
            }
            node = postfix(self.since(from))?;
        }
    }

    /// Call arguments, up to and with the closing parenthesis.
    fn arguments(&mut self) -> Result<(), Unsupported> {
        if self.eat(b')') {
            return Ok(());
        }
        loop {
            self.sum()?;
            if self.eat(b')') {
                return Ok(());
            }
            if !self.eat(b',') {
                return Err(Unsupported);
            }
        }
    }

    fn primary(&mut self) -> Result<Node<'a>, Unsupported> {
        let from = self.at;
        if self.eat(b'w') {
            return Ok(Node {
                text: self.since(from),
                kind: Kind::Atom,
            });
        }
        if !self.eat(b'(') {
            return Err(Unsupported);
        }
        let inner = self.sum()?;
        // rustfmt removes nested parentheses.
        if !self.eat(b')') || matches!(inner.kind, Kind::Paren(_)) {
            return Err(Unsupported);
        }
        Ok(Node {
            text: self.since(from),
            kind: Kind::Paren(Box::new(inner)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::{Line, parse};

    #[test]
    fn spacing_rustfmt_would_change_is_not_taken() {
        for expr in [
            "a+b", "a  + b", "a + b ", "- a", "((a))", "f(a,b)", "f( a)", "x as f64", "a.b ()",
            "a + ", "&a",
        ] {
            assert!(parse(expr).is_err(), "{expr}");
        }
        for expr in [
            "a + -b",
            "f(a, b)",
            "(a + b).powi(2)",
            "-x.sqrt() / 2.0",
            "T::from(p.w)",
        ] {
            assert_eq!(parse(expr).map(|n| n.text), Ok(expr), "{expr}");
        }
    }

    #[test]
    fn precedence_and_associativity_are_rusts() {
        let shape =
            |e: &str| format!("{:?}", parse(e).unwrap().kind).replace(char::is_whitespace, "");
        // a - b + c is (a - b) + c; -a * b is (-a) * b.
        assert!(
            shape("a - b + c").starts_with("Binary(\"+\",Node{text:\"a-b\""),
            "{}",
            shape("a - b + c")
        );
        assert!(
            shape("-a * b").starts_with("Binary(\"*\",Node{text:\"-a\""),
            "{}",
            shape("-a * b")
        );
        assert!(shape("-a.b()").starts_with("Neg("), "{}", shape("-a.b()"));
    }

    #[test]
    fn only_patterns_certainly_one_item_a_line_are_taken() {
        let many: Vec<String> = (0..12).map(|i| format!("item_number_{i}")).collect();
        let line = format!("    let [{}] = *state;", many.join(", "));
        assert!(matches!(Line::parse(&line), Some(Line::Pattern { .. })));
        // Short items (several to a line) or a short list: rustfmt's choice.
        let short: Vec<String> = (0..40).map(|i| format!("a{i}")).collect();
        assert!(Line::parse(&format!("let [{}] = s;", short.join(", "))).is_none());
        assert!(Line::parse("let [sin_phi_cos_delta, b] = s;").is_none());
    }
}
