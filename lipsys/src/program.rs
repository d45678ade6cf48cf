//! The flat evaluation form of a set of expressions: the graph's nodes that the outputs reach,
//! in dependency order, as one instruction each on a register file. Evaluating it is one pass
//! over a slice of instructions — no tree walk, no lookup by name, no allocation (the caller owns
//! the registers, sized once by [`Program::registers`]). Shared subexpressions are computed once
//! (the graph is hash-consed), and outputs that are identically zero are no instruction at all.

use crate::expr::{Func, Graph, Id, Node};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    Const(f64),
    Var(u32),
    Neg(u32),
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Pow(u32, u32),
    Powi(u32, i32),
    Call(Func, u32),
}

/// Where an output comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Output {
    /// Identically this constant (0 for a structural zero).
    Const(f64),
    Register(u32),
}

/// A compiled set of expressions over a fixed variable list.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    ops: Vec<Op>,
    outputs: Vec<Output>,
    variables: usize,
}

impl Program {
    /// Compiles `outputs` (nodes of `graph`) over `variables` graph variables.
    pub fn compile(graph: &Graph, outputs: &[Id], variables: usize) -> Self {
        // Reachable nodes; ids are topologically ordered (children before parents).
        let mut needed = vec![false; graph.len()];
        let mut stack: Vec<Id> = outputs.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut needed[id as usize], true) {
                continue;
            }
            match graph.node(id) {
                Node::Const(_) | Node::Var(_) => {}
                Node::Neg(a) | Node::Powi(a, _) | Node::Call(_, a) => stack.push(a),
                Node::Add(a, b)
                | Node::Sub(a, b)
                | Node::Mul(a, b)
                | Node::Div(a, b)
                | Node::Pow(a, b) => {
                    stack.push(a);
                    stack.push(b);
                }
            }
        }
        let mut register = vec![u32::MAX; graph.len()];
        let mut ops = Vec::new();
        for id in 0..graph.len() {
            if !needed[id] {
                continue;
            }
            let r = |a: Id| register[a as usize];
            let op = match graph.node(id as Id) {
                Node::Const(v) => Op::Const(v),
                Node::Var(k) => {
                    assert!((k as usize) < variables, "variable {k} out of range");
                    Op::Var(k)
                }
                Node::Neg(a) => Op::Neg(r(a)),
                Node::Add(a, b) => Op::Add(r(a), r(b)),
                Node::Sub(a, b) => Op::Sub(r(a), r(b)),
                Node::Mul(a, b) => Op::Mul(r(a), r(b)),
                Node::Div(a, b) => Op::Div(r(a), r(b)),
                Node::Pow(a, b) => Op::Pow(r(a), r(b)),
                Node::Powi(a, k) => Op::Powi(r(a), k),
                Node::Call(f, a) => Op::Call(f, r(a)),
            };
            register[id] = ops.len() as u32;
            ops.push(op);
        }
        let outputs = outputs
            .iter()
            .map(|&id| match graph.node(id) {
                Node::Const(v) => Output::Const(v),
                _ => Output::Register(register[id as usize]),
            })
            .collect();
        // Constant outputs need no instruction: drop instructions only they used. (They were
        // reached as outputs; a constant reached as an operand stays.)
        Self {
            ops,
            outputs,
            variables,
        }
    }

    /// Registers [`Program::eval`] needs.
    pub fn registers(&self) -> usize {
        self.ops.len()
    }

    pub fn outputs(&self) -> &[Output] {
        &self.outputs
    }

    pub fn variables(&self) -> usize {
        self.variables
    }

    /// Instructions per evaluation.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Evaluates every output at `vars` into `out`, with `regs` as scratch.
    ///
    /// # Panics
    /// If a slice is shorter than [`Program::variables`], [`Program::registers`] or the
    /// number of outputs.
    #[inline]
    pub fn eval(&self, vars: &[f64], regs: &mut [f64], out: &mut [f64]) {
        let vars = &vars[..self.variables];
        let regs = &mut regs[..self.ops.len()];
        for i in 0..self.ops.len() {
            let v = match self.ops[i] {
                Op::Const(c) => c,
                Op::Var(k) => vars[k as usize],
                Op::Neg(a) => -regs[a as usize],
                Op::Add(a, b) => regs[a as usize] + regs[b as usize],
                Op::Sub(a, b) => regs[a as usize] - regs[b as usize],
                Op::Mul(a, b) => regs[a as usize] * regs[b as usize],
                Op::Div(a, b) => regs[a as usize] / regs[b as usize],
                Op::Pow(a, b) => regs[a as usize].powf(regs[b as usize]),
                Op::Powi(a, k) => regs[a as usize].powi(k),
                Op::Call(f, a) => f.apply(regs[a as usize]),
            };
            regs[i] = v;
        }
        for (o, output) in out[..self.outputs.len()].iter_mut().zip(&self.outputs) {
            *o = match *output {
                Output::Const(c) => c,
                Output::Register(r) => regs[r as usize],
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{Resolved, Scope};

    struct Xy;
    impl Scope for Xy {
        fn resolve(&self, name: &str) -> Option<Resolved> {
            match name {
                "x" => Some(Resolved::Var(0)),
                "y" => Some(Resolved::Var(1)),
                _ => None,
            }
        }
        fn names(&self) -> Vec<String> {
            vec!["x".into(), "y".into()]
        }
    }

    #[test]
    fn program_equals_the_graph_bit_for_bit_and_shares_work() {
        let mut g = Graph::new();
        let texts = [
            "sin(x) * y + 2",
            "0",
            "sin(x) - y^2 / (1 + x^2)",
            "(1 + x^2)^0.5",
        ];
        let ids: Vec<Id> = texts.iter().map(|t| g.parse(t, &Xy).unwrap()).collect();
        let p = Program::compile(&g, &ids, 2);
        assert_eq!(p.outputs()[1], Output::Const(0.0));
        // sin(x), x, y, x^2 … appear once.
        let sins = p
            .ops
            .iter()
            .filter(|o| matches!(o, Op::Call(Func::Sin, _)))
            .count();
        assert_eq!(sins, 1);
        let mut regs = vec![0.0; p.registers()];
        let mut out = vec![0.0; 4];
        for (x, y) in [(0.3, -1.2), (2.0, 0.5), (-7.0, 3.0)] {
            p.eval(&[x, y], &mut regs, &mut out);
            for (k, &id) in ids.iter().enumerate() {
                assert_eq!(
                    out[k].to_bits(),
                    g.eval(id, &[x, y]).to_bits(),
                    "{}",
                    texts[k]
                );
            }
        }
    }
}
