//! Expressions of the system file: parsed by `evalexpr`, checked and folded into one shared
//! expression graph (a DAG with hash-consing, so that `sin(theta)` written twice, or appearing in
//! f and in its Jacobian, is one node), differentiated symbolically, and bounded over a box by
//! interval arithmetic ([`crate::interval`]). [`crate::program`] compiles a set of nodes to the
//! flat program that is evaluated per step.
//!
//! The grammar is evalexpr's arithmetic: numbers (`3`, `-3.33`, `1e-3`), names, `+ - * / ^`,
//! unary minus, parentheses, and the functions of [`Func`] written with one argument, `sin(x)`.
//! Anything else evalexpr accepts (comparisons, strings, assignments, tuples) is refused with
//! the construct named.
// Clippy: the graph's constructors take and return ids, not values.
#![allow(clippy::should_implement_trait)]
// Clippy: a guard `z == 0.0` matches −0.0 too, which is what constant folding needs, and reads as the arithmetic rule it is.
#![allow(clippy::redundant_guards)]

use std::collections::HashMap;

/// Index of a node in a [`Graph`].
pub type Id = u32;

/// One-argument functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Sqrt,
    Abs,
    /// sign(x) ∈ {−1, 0, 1}: the derivative of |x|.
    Sign,
}

impl Func {
    pub const ALL: [Func; 14] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Sinh,
        Func::Cosh,
        Func::Tanh,
        Func::Exp,
        Func::Ln,
        Func::Sqrt,
        Func::Abs,
        Func::Sign,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Sqrt => "sqrt",
            Func::Abs => "abs",
            Func::Sign => "sign",
        }
    }

    /// The name as written in a file (`log` is accepted for `ln`).
    pub fn from_name(name: &str) -> Option<Func> {
        match name {
            "log" => Some(Func::Ln),
            _ => Func::ALL.into_iter().find(|f| f.name() == name),
        }
    }

    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Sinh => x.sinh(),
            Func::Cosh => x.cosh(),
            Func::Tanh => x.tanh(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Sqrt => x.sqrt(),
            Func::Abs => x.abs(),
            Func::Sign => {
                if x > 0.0 {
                    1.0
                } else if x < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
        }
    }
}

/// A node of the graph; children always have smaller ids than their parent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Node {
    Const(f64),
    /// The k-th variable of the graph's variable list.
    Var(u32),
    Neg(Id),
    Add(Id, Id),
    Sub(Id, Id),
    Mul(Id, Id),
    Div(Id, Id),
    /// x^y with a non-integer or non-constant exponent.
    Pow(Id, Id),
    /// x^k with a constant integer exponent.
    Powi(Id, i32),
    Call(Func, Id),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Const(u64),
    Var(u32),
    Neg(Id),
    Add(Id, Id),
    Sub(Id, Id),
    Mul(Id, Id),
    Div(Id, Id),
    Pow(Id, Id),
    Powi(Id, i32),
    Call(Func, Id),
}

impl Node {
    fn key(self) -> Key {
        match self {
            // −0.0 and 0.0 are one constant (folding must not split them).
            Node::Const(v) => Key::Const(if v == 0.0 { 0 } else { v.to_bits() }),
            Node::Var(k) => Key::Var(k),
            Node::Neg(a) => Key::Neg(a),
            Node::Add(a, b) => Key::Add(a.min(b), a.max(b)),
            Node::Sub(a, b) => Key::Sub(a, b),
            Node::Mul(a, b) => Key::Mul(a.min(b), a.max(b)),
            Node::Div(a, b) => Key::Div(a, b),
            Node::Pow(a, b) => Key::Pow(a, b),
            Node::Powi(a, k) => Key::Powi(a, k),
            Node::Call(f, a) => Key::Call(f, a),
        }
    }
}

/// The expression graph of one system: every node of f, of its Jacobian and of the matrix
/// entries written as expressions.
#[derive(Debug, Clone, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Key, Id>,
}

/// Why an expression was refused. `column` is 1-based, in the expression's own text.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExprError {
    #[error("does not parse: {message}{}", column.map(|c| format!(" (column {c})")).unwrap_or_default())]
    Syntax {
        message: String,
        column: Option<usize>,
    },
    #[error("unknown name `{name}` at column {column}{}", nearest.as_ref().map(|n| format!(" (nearest: `{n}`)")).unwrap_or_default())]
    UnknownName {
        name: String,
        column: usize,
        nearest: Option<String>,
    },
    #[error("unknown function `{name}` at column {column}{}; functions: {}", nearest.as_ref().map(|n| format!(" (nearest: `{n}`)")).unwrap_or_default(), Func::ALL.map(Func::name).join(", "))]
    UnknownFunction {
        name: String,
        column: usize,
        nearest: Option<String>,
    },
    #[error("{0} is not allowed in an expression of the system file")]
    Unsupported(String),
    #[error("evaluates to a non-finite value ({0})")]
    NonFinite(f64),
}

/// How names resolve while an expression is read: to a variable of the graph, or to a
/// constant (a parameter, already evaluated).
pub trait Scope {
    fn resolve(&self, name: &str) -> Option<Resolved>;
    /// Every name the scope knows, for the "nearest" hint.
    fn names(&self) -> Vec<String>;
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resolved {
    Var(u32),
    Const(f64),
}

/// The closest of `candidates` to `name` (Jaro–Winkler, case-insensitive), if any is close.
pub fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    let lower = name.to_lowercase();
    candidates
        .into_iter()
        .map(|c| (strsim::jaro_winkler(&lower, &c.to_lowercase()), c))
        .filter(|(score, _)| *score >= 0.7)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c.to_string())
}

/// 1-based column of the first occurrence of identifier `name` in `text` as a whole word.
pub fn column_of(text: &str, name: &str) -> usize {
    let bytes = text.as_bytes();
    let is_word = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'.' || c == b':';
    let mut from = 0;
    while let Some(pos) = text[from..].find(name) {
        let start = from + pos;
        let end = start + name.len();
        let before = start == 0 || !is_word(bytes[start - 1]);
        let after = end >= bytes.len() || !is_word(bytes[end]);
        if before && after {
            return text[..start].chars().count() + 1;
        }
        from = start + 1;
    }
    1
}

/// What evalexpr does not say: where a syntax error is. Finds the first character that cannot
/// start or continue a token, two binary operators in a row, or an unbalanced parenthesis.
fn locate_syntax_error(text: &str) -> Option<(String, usize)> {
    let mut depth: Vec<usize> = Vec::new();
    let mut previous: Option<char> = None;
    for (i, c) in text.chars().enumerate() {
        let column = i + 1;
        match c {
            '(' => depth.push(column),
            ')' => {
                if depth.pop().is_none() {
                    return Some(("`)` without a matching `(`".into(), column));
                }
            }
            '*' | '/' | '^' => {
                if let Some(p) = previous
                    && matches!(p, '+' | '-' | '*' | '/' | '^' | '(')
                {
                    return Some((format!("`{c}` has no left operand after `{p}`"), column));
                }
            }
            c if c.is_ascii_alphanumeric() || c == '_' || c == '.' || c.is_whitespace() => {}
            '+' | '-' => {}
            other => return Some((format!("unexpected character `{other}`"), column)),
        }
        if !c.is_whitespace() {
            previous = Some(c);
        }
    }
    if let Some(column) = depth.pop() {
        return Some(("`(` is never closed".into(), column));
    }
    if let Some(p @ ('+' | '-' | '*' | '/' | '^')) = previous {
        return Some((format!("`{p}` has no right operand"), text.chars().count()));
    }
    None
}

impl Graph {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn node(&self, id: Id) -> Node {
        self.nodes[id as usize]
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The constant value of a node, if it is one.
    pub fn constant(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(v) => Some(v),
            _ => None,
        }
    }

    pub fn is_zero(&self, id: Id) -> bool {
        self.constant(id) == Some(0.0)
    }

    fn intern(&mut self, node: Node) -> Id {
        let key = node.key();
        if let Some(&id) = self.index.get(&key) {
            return id;
        }
        let id = self.nodes.len() as Id;
        self.nodes.push(node);
        self.index.insert(key, id);
        id
    }

    pub fn num(&mut self, v: f64) -> Id {
        self.intern(Node::Const(if v == 0.0 { 0.0 } else { v }))
    }

    pub fn var(&mut self, k: u32) -> Id {
        self.intern(Node::Var(k))
    }

    pub fn neg(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(v) => self.num(-v),
            Node::Neg(inner) => inner,
            _ => self.intern(Node::Neg(a)),
        }
    }

    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.constant(a), self.constant(b)) {
            (Some(x), Some(y)) => self.num(x + y),
            (Some(z), _) if z == 0.0 => b,
            (_, Some(z)) if z == 0.0 => a,
            _ => match self.node(b) {
                Node::Neg(inner) => self.sub(a, inner),
                _ => self.intern(Node::Add(a, b)),
            },
        }
    }

    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        match (self.constant(a), self.constant(b)) {
            (Some(x), Some(y)) => self.num(x - y),
            (Some(z), _) if z == 0.0 => self.neg(b),
            (_, Some(z)) if z == 0.0 => a,
            _ if a == b => self.num(0.0),
            _ => self.intern(Node::Sub(a, b)),
        }
    }

    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        match (self.constant(a), self.constant(b)) {
            (Some(x), Some(y)) => self.num(x * y),
            (Some(z), _) | (_, Some(z)) if z == 0.0 => self.num(0.0),
            (Some(o), _) if o == 1.0 => b,
            (_, Some(o)) if o == 1.0 => a,
            (Some(m), _) if m == -1.0 => self.neg(b),
            (_, Some(m)) if m == -1.0 => self.neg(a),
            _ => self.intern(Node::Mul(a, b)),
        }
    }

    pub fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.constant(a), self.constant(b)) {
            (Some(x), Some(y)) => self.num(x / y),
            (Some(z), _) if z == 0.0 => self.num(0.0),
            (_, Some(o)) if o == 1.0 => a,
            _ => self.intern(Node::Div(a, b)),
        }
    }

    pub fn powi(&mut self, a: Id, k: i32) -> Id {
        match (self.constant(a), k) {
            (Some(x), _) => self.num(x.powi(k)),
            (_, 0) => self.num(1.0),
            (_, 1) => a,
            _ => self.intern(Node::Powi(a, k)),
        }
    }

    pub fn pow(&mut self, a: Id, b: Id) -> Id {
        match (self.constant(a), self.constant(b)) {
            (Some(x), Some(y)) => self.num(x.powf(y)),
            (_, Some(y)) if y.fract() == 0.0 && y.abs() <= i32::MAX as f64 => {
                self.powi(a, y as i32)
            }
            _ => self.intern(Node::Pow(a, b)),
        }
    }

    pub fn call(&mut self, f: Func, a: Id) -> Id {
        match self.constant(a) {
            Some(x) => self.num(f.apply(x)),
            None => self.intern(Node::Call(f, a)),
        }
    }

    /// Parses `text` and adds it to the graph, names resolved through `scope`.
    pub fn parse(&mut self, text: &str, scope: &dyn Scope) -> Result<Id, ExprError> {
        if text.trim().is_empty() {
            return Err(ExprError::Syntax {
                message: "empty expression (write 0 for a zero entry)".into(),
                column: Some(1),
            });
        }
        // evalexpr says what is wrong but not where; and it builds trees for some malformed
        // input (`x**2`). A scan for the common mistakes first gives the column.
        if let Some((message, column)) = locate_syntax_error(text) {
            return Err(ExprError::Syntax {
                message,
                column: Some(column),
            });
        }
        let tree = match evalexpr::build_operator_tree::<evalexpr::DefaultNumericTypes>(text) {
            Ok(tree) => tree,
            Err(e) => {
                let located = locate_syntax_error(text);
                return Err(ExprError::Syntax {
                    message: match &located {
                        Some((what, _)) => format!("{what} ({e})"),
                        None => e.to_string(),
                    },
                    column: located.map(|(_, c)| c),
                });
            }
        };
        let id = self.lower(&tree, text, scope)?;
        // evalexpr builds a tree for some malformed input (`x**2`, `3 +* x`); its nodes then
        // have a missing operand, refused in `lower`, so reaching here means a sound tree.
        Ok(id)
    }

    fn operands<'t>(
        node: &'t evalexpr::Node,
        want: usize,
        what: &str,
        text: &str,
    ) -> Result<&'t [evalexpr::Node], ExprError> {
        let children = node.children();
        if children.len() == want {
            Ok(children)
        } else {
            let located = locate_syntax_error(text);
            Err(ExprError::Syntax {
                message: match &located {
                    Some((m, _)) => m.clone(),
                    None => format!("`{what}` is missing an operand"),
                },
                column: located.map(|(_, c)| c),
            })
        }
    }

    fn lower(
        &mut self,
        node: &evalexpr::Node,
        text: &str,
        scope: &dyn Scope,
    ) -> Result<Id, ExprError> {
        use evalexpr::Operator as Op;
        let binary = |g: &mut Self, what: &str| -> Result<(Id, Id), ExprError> {
            let c = Self::operands(node, 2, what, text)?;
            let a = g.lower(&c[0], text, scope)?;
            let b = g.lower(&c[1], text, scope)?;
            Ok((a, b))
        };
        match node.operator() {
            Op::RootNode => {
                let c = node.children();
                match c.len() {
                    1 => self.lower(&c[0], text, scope),
                    0 => Err(ExprError::Syntax {
                        message: "empty parentheses".into(),
                        column: text.find("()").map(|p| p + 1),
                    }),
                    _ => Err(ExprError::Unsupported("a sequence of values".into())),
                }
            }
            Op::Add => {
                let (a, b) = binary(self, "+")?;
                Ok(self.add(a, b))
            }
            Op::Sub => {
                let (a, b) = binary(self, "-")?;
                Ok(self.sub(a, b))
            }
            Op::Mul => {
                let (a, b) = binary(self, "*")?;
                Ok(self.mul(a, b))
            }
            Op::Div => {
                let (a, b) = binary(self, "/")?;
                Ok(self.div(a, b))
            }
            Op::Exp => {
                let (a, b) = binary(self, "^")?;
                Ok(self.pow(a, b))
            }
            Op::Neg => {
                let c = Self::operands(node, 1, "-", text)?;
                let a = self.lower(&c[0], text, scope)?;
                Ok(self.neg(a))
            }
            Op::Const { value } => match value {
                evalexpr::Value::Float(v) => Ok(self.num(*v)),
                evalexpr::Value::Int(v) => Ok(self.num(*v as f64)),
                other => Err(ExprError::Unsupported(format!("the constant {other}"))),
            },
            Op::VariableIdentifierRead { identifier } => match scope.resolve(identifier) {
                Some(Resolved::Var(k)) => Ok(self.var(k)),
                Some(Resolved::Const(v)) => Ok(self.num(v)),
                None => {
                    let names = scope.names();
                    Err(ExprError::UnknownName {
                        name: identifier.clone(),
                        column: column_of(text, identifier),
                        nearest: nearest(identifier, names.iter().map(String::as_str)),
                    })
                }
            },
            Op::FunctionIdentifier { identifier } => {
                if scope.resolve(identifier).is_some() {
                    return Err(ExprError::Syntax {
                        message: format!("an operator is missing after `{identifier}`"),
                        column: Some(column_of(text, identifier) + identifier.chars().count()),
                    });
                }
                let Some(f) = Func::from_name(identifier) else {
                    return Err(ExprError::UnknownFunction {
                        name: identifier.clone(),
                        column: column_of(text, identifier),
                        nearest: nearest(identifier, Func::ALL.map(Func::name)),
                    });
                };
                let c = Self::operands(node, 1, identifier, text)?;
                // The argument is a parenthesised root node holding one expression.
                let a = self.lower(&c[0], text, scope)?;
                Ok(self.call(f, a))
            }
            Op::Mod => Err(ExprError::Unsupported(
                "`%` (modulo: not differentiable)".into(),
            )),
            other => Err(ExprError::Unsupported(format!("`{other}`"))),
        }
    }

    /// ∂(node)/∂(variable k), added to the graph.
    pub fn derivative(&mut self, id: Id, k: u32, memo: &mut HashMap<Id, Id>) -> Id {
        if let Some(&d) = memo.get(&id) {
            return d;
        }
        let d = match self.node(id) {
            Node::Const(_) => self.num(0.0),
            Node::Var(j) => self.num(if j == k { 1.0 } else { 0.0 }),
            Node::Neg(a) => {
                let da = self.derivative(a, k, memo);
                self.neg(da)
            }
            Node::Add(a, b) => {
                let (da, db) = (self.derivative(a, k, memo), self.derivative(b, k, memo));
                self.add(da, db)
            }
            Node::Sub(a, b) => {
                let (da, db) = (self.derivative(a, k, memo), self.derivative(b, k, memo));
                self.sub(da, db)
            }
            Node::Mul(a, b) => {
                let (da, db) = (self.derivative(a, k, memo), self.derivative(b, k, memo));
                let left = self.mul(da, b);
                let right = self.mul(a, db);
                self.add(left, right)
            }
            Node::Div(a, b) => {
                // (a/b)' = a'/b − a b'/b²
                let (da, db) = (self.derivative(a, k, memo), self.derivative(b, k, memo));
                let first = self.div(da, b);
                let b2 = self.powi(b, 2);
                let num = self.mul(a, db);
                let second = self.div(num, b2);
                self.sub(first, second)
            }
            Node::Powi(a, n) => {
                let da = self.derivative(a, k, memo);
                let lower = self.powi(a, n - 1);
                let coef = self.num(n as f64);
                let scaled = self.mul(coef, lower);
                self.mul(scaled, da)
            }
            Node::Pow(a, b) => {
                // (a^b)' = a^b (b' ln a + b a'/a)
                let (da, db) = (self.derivative(a, k, memo), self.derivative(b, k, memo));
                let ln_a = self.call(Func::Ln, a);
                let t1 = self.mul(db, ln_a);
                let ratio = self.div(da, a);
                let t2 = self.mul(b, ratio);
                let sum = self.add(t1, t2);
                self.mul(id, sum)
            }
            Node::Call(f, a) => {
                let da = self.derivative(a, k, memo);
                if self.is_zero(da) {
                    self.num(0.0)
                } else {
                    let outer = self.outer_derivative(f, a, id);
                    self.mul(outer, da)
                }
            }
        };
        memo.insert(id, d);
        d
    }

    /// f'(a) for `node` = f(a).
    fn outer_derivative(&mut self, f: Func, a: Id, node: Id) -> Id {
        let one = self.num(1.0);
        match f {
            Func::Sin => self.call(Func::Cos, a),
            Func::Cos => {
                let s = self.call(Func::Sin, a);
                self.neg(s)
            }
            Func::Tan => {
                let t2 = self.powi(node, 2);
                self.add(one, t2)
            }
            Func::Asin | Func::Acos => {
                let a2 = self.powi(a, 2);
                let d = self.sub(one, a2);
                let r = self.call(Func::Sqrt, d);
                let inv = self.div(one, r);
                if f == Func::Asin { inv } else { self.neg(inv) }
            }
            Func::Atan => {
                let a2 = self.powi(a, 2);
                let d = self.add(one, a2);
                self.div(one, d)
            }
            Func::Sinh => self.call(Func::Cosh, a),
            Func::Cosh => self.call(Func::Sinh, a),
            Func::Tanh => {
                let t2 = self.powi(node, 2);
                self.sub(one, t2)
            }
            Func::Exp => node,
            Func::Ln => self.div(one, a),
            Func::Sqrt => {
                let half = self.num(0.5);
                self.div(half, node)
            }
            Func::Abs => self.call(Func::Sign, a),
            Func::Sign => self.num(0.0),
        }
    }

    /// Evaluates one node at `vars` by walking the graph (design time only: per-step
    /// evaluation goes through [`crate::program::Program`]).
    pub fn eval(&self, id: Id, vars: &[f64]) -> f64 {
        let x = |g: &Self, a: Id| g.eval(a, vars);
        match self.node(id) {
            Node::Const(v) => v,
            Node::Var(k) => vars[k as usize],
            Node::Neg(a) => -x(self, a),
            Node::Add(a, b) => x(self, a) + x(self, b),
            Node::Sub(a, b) => x(self, a) - x(self, b),
            Node::Mul(a, b) => x(self, a) * x(self, b),
            Node::Div(a, b) => x(self, a) / x(self, b),
            Node::Pow(a, b) => x(self, a).powf(x(self, b)),
            Node::Powi(a, n) => x(self, a).powi(n),
            Node::Call(f, a) => f.apply(x(self, a)),
        }
    }

    /// Whether variable `k` appears under `id`.
    pub fn depends_on(&self, id: Id, k: u32) -> bool {
        match self.node(id) {
            Node::Const(_) => false,
            Node::Var(j) => j == k,
            Node::Neg(a) | Node::Powi(a, _) | Node::Call(_, a) => self.depends_on(a, k),
            Node::Add(a, b)
            | Node::Sub(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Pow(a, b) => self.depends_on(a, k) || self.depends_on(b, k),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Names(Vec<&'static str>);
    impl Scope for Names {
        fn resolve(&self, name: &str) -> Option<Resolved> {
            if name == "g" {
                return Some(Resolved::Const(9.81));
            }
            self.0
                .iter()
                .position(|n| *n == name)
                .map(|k| Resolved::Var(k as u32))
        }
        fn names(&self) -> Vec<String> {
            self.0.iter().map(|s| s.to_string()).collect()
        }
    }

    fn scope() -> Names {
        Names(vec!["theta_m", "omega_m", "theta_l", "omega_l"])
    }

    #[test]
    fn parses_and_evaluates_with_parameters_folded() {
        let mut g = Graph::new();
        let id = g
            .parse("-3.33 * sin(theta_l) + g * 1e-3", &scope())
            .unwrap();
        let v = g.eval(id, &[0.0, 0.0, 0.4, 0.0]);
        assert_eq!(v, -3.33 * 0.4f64.sin() + 9.81e-3);
        // "0" is the zero constant, so a structural zero is seen as one.
        let z = g.parse("0", &scope()).unwrap();
        assert!(g.is_zero(z));
        let z = g.parse("theta_m - theta_m", &scope()).unwrap();
        assert!(g.is_zero(z));
    }

    #[test]
    fn shared_subexpressions_are_one_node() {
        let mut g = Graph::new();
        let a = g.parse("sin(theta_l) * 2", &scope()).unwrap();
        let before = g.len();
        let b = g.parse("2 * sin(theta_l)", &scope()).unwrap();
        assert_eq!(a, b);
        assert_eq!(g.len(), before);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let mut g = Graph::new();
        let texts = [
            "-3.33 * sin(theta_l)",
            "theta_m^3 / (1 + omega_m^2) - exp(-theta_l) * cos(omega_l)",
            "sqrt(1 + theta_m^2) * tanh(omega_m) + atan(theta_l) * ln(2 + omega_l^2)",
            "(1 + theta_m^2)^omega_m",
            "abs(theta_m) * omega_l + asin(theta_l / 4) + cosh(omega_m) - tan(omega_l)",
        ];
        let x = [0.3, -0.7, 0.45, 1.1];
        for text in texts {
            let id = g.parse(text, &scope()).unwrap();
            for k in 0..4 {
                let d = g.derivative(id, k, &mut HashMap::new());
                let h = 1e-6;
                let (mut plus, mut minus) = (x, x);
                plus[k as usize] += h;
                minus[k as usize] -= h;
                let fd = (g.eval(id, &plus) - g.eval(id, &minus)) / (2.0 * h);
                let exact = g.eval(d, &x);
                assert!(
                    (fd - exact).abs() <= 1e-6 * (1.0 + exact.abs()),
                    "∂({text})/∂x{k}: {exact} vs finite difference {fd}"
                );
            }
        }
    }

    #[test]
    fn errors_name_the_column_and_the_nearest_name() {
        let mut g = Graph::new();
        let e = g.parse("-3.33 * sin(theta_1)", &scope()).unwrap_err();
        assert_eq!(
            e,
            ExprError::UnknownName {
                name: "theta_1".into(),
                column: 13,
                nearest: Some("theta_l".into())
            }
        );
        assert!(e.to_string().contains("nearest: `theta_l`"), "{e}");
        let e = g.parse("sine(theta_l)", &scope()).unwrap_err();
        assert!(
            matches!(&e, ExprError::UnknownFunction { nearest: Some(n), column: 1, .. } if n == "sin"),
            "{e}"
        );
        for (text, column) in [
            ("sin(theta_l", 4),
            ("theta_m **2", 10),
            ("3 +* theta_m", 4),
            ("theta_m $ 2", 9),
            ("theta_m omega_m", 8),
            ("theta_m *", 9),
        ] {
            match g.parse(text, &scope()) {
                Err(ExprError::Syntax {
                    column: Some(c), ..
                }) => assert_eq!(c, column, "{text}"),
                other => panic!("{text}: {other:?}"),
            }
        }
        assert!(matches!(
            g.parse("theta_m > 1", &scope()),
            Err(ExprError::Syntax {
                column: Some(9),
                ..
            })
        ));
        assert!(matches!(
            g.parse("theta_m % 2", &scope()),
            Err(ExprError::Syntax {
                column: Some(9),
                ..
            })
        ));
        assert!(matches!(
            g.parse("  ", &scope()),
            Err(ExprError::Syntax { .. })
        ));
    }
}
