//! Interval arithmetic with outward rounding, for upper bounds of |∂f_i/∂x_j| over a box.
//!
//! Every operation returns an interval that contains the exact result for every point of its
//! operands: the floating-point end points are widened by one ulp each way (and, for the
//! library functions, by a relative 4 ulp, since libm's sin/exp/… are not correctly rounded),
//! so the bound stays a bound whatever rounding the operations did. An unbounded variable is
//! [`Interval::ENTIRE`]; sin and cos of it are still [−1, 1].
// Clippy: interval operations are named methods (outward rounding is not the operators' semantics).
#![allow(clippy::should_implement_trait)]

use crate::expr::{Func, Graph, Id, Node};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

fn down(x: f64) -> f64 {
    if x.is_finite() { x.next_down() } else { x }
}

fn up(x: f64) -> f64 {
    if x.is_finite() { x.next_up() } else { x }
}

/// Widening for a library function's result (a few ulp relative, plus the smallest normal).
fn widen(lo: f64, hi: f64) -> Interval {
    let pad = |x: f64| 4.0 * f64::EPSILON * x.abs() + f64::MIN_POSITIVE;
    Interval {
        lo: if lo.is_finite() { lo - pad(lo) } else { lo },
        hi: if hi.is_finite() { hi + pad(hi) } else { hi },
    }
}

impl Interval {
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    pub fn new(lo: f64, hi: f64) -> Self {
        debug_assert!(lo <= hi, "{lo} > {hi}");
        Self { lo, hi }
    }

    pub fn point(x: f64) -> Self {
        Self { lo: x, hi: x }
    }

    /// max |x| over the interval.
    pub fn magnitude(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    fn is_nan(self) -> bool {
        self.lo.is_nan() || self.hi.is_nan()
    }

    fn sanitize(self) -> Self {
        if self.is_nan() { Self::ENTIRE } else { self }
    }

    pub fn neg(self) -> Self {
        Self::new(-self.hi, -self.lo)
    }

    pub fn add(self, o: Self) -> Self {
        Self {
            lo: down(self.lo + o.lo),
            hi: up(self.hi + o.hi),
        }
        .sanitize()
    }

    pub fn sub(self, o: Self) -> Self {
        self.add(o.neg())
    }

    pub fn mul(self, o: Self) -> Self {
        // 0 · ∞ is taken as 0: a zero factor bounds the product whatever the other is.
        let p = |a: f64, b: f64| if a == 0.0 || b == 0.0 { 0.0 } else { a * b };
        let c = [
            p(self.lo, o.lo),
            p(self.lo, o.hi),
            p(self.hi, o.lo),
            p(self.hi, o.hi),
        ];
        let lo = c.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self {
            lo: down(lo),
            hi: up(hi),
        }
        .sanitize()
    }

    pub fn recip(self) -> Self {
        if self.contains(0.0) {
            return Self::ENTIRE;
        }
        Self {
            lo: down(1.0 / self.hi),
            hi: up(1.0 / self.lo),
        }
    }

    pub fn div(self, o: Self) -> Self {
        self.mul(o.recip())
    }

    pub fn powi(self, k: i32) -> Self {
        if k == 0 {
            return Self::point(1.0);
        }
        if k < 0 {
            return self.powi(-k).recip();
        }
        let (a, b) = (self.lo.powi(k), self.hi.powi(k));
        let r = if k % 2 == 1 {
            Interval::new(a, b)
        } else if self.contains(0.0) {
            Interval::new(0.0, a.max(b))
        } else {
            Interval::new(a.min(b), a.max(b))
        };
        widen(r.lo, r.hi).sanitize()
    }

    pub fn pow(self, e: Self) -> Self {
        // a^b = exp(b ln a), defined for a > 0.
        if self.lo <= 0.0 {
            return Self::ENTIRE;
        }
        e.mul(self.call(Func::Ln)).call(Func::Exp)
    }

    /// Whether the interval contains a point t0 + 2πk.
    fn contains_phase(self, t0: f64) -> bool {
        let two_pi = std::f64::consts::TAU;
        let k = ((self.lo - t0) / two_pi).ceil();
        // A little slack: the end points are widened anyway, and missing an extremum would
        // make the bound wrong.
        t0 + k * two_pi <= self.hi + 1e-12 * (1.0 + self.hi.abs())
            || t0 + (k - 1.0) * two_pi >= self.lo - 1e-12 * (1.0 + self.lo.abs())
    }

    fn monotone(self, f: fn(f64) -> f64, increasing: bool) -> Self {
        let (a, b) = (f(self.lo), f(self.hi));
        let (lo, hi) = if increasing { (a, b) } else { (b, a) };
        widen(lo, hi).sanitize()
    }

    pub fn call(self, f: Func) -> Self {
        use std::f64::consts::{FRAC_PI_2, PI};
        let entire = !(self.lo.is_finite() && self.hi.is_finite());
        match f {
            Func::Sin | Func::Cos => {
                let shift = if f == Func::Sin { 0.0 } else { FRAC_PI_2 };
                // cos(x) = sin(x + π/2): the maxima of sin at π/2 + 2πk, minima at −π/2 + 2πk.
                if entire || self.hi - self.lo >= std::f64::consts::TAU {
                    return Interval::new(-1.0, 1.0);
                }
                let (a, b) = (f.apply(self.lo), f.apply(self.hi));
                let hi = if self.contains_phase(FRAC_PI_2 - shift) {
                    1.0
                } else {
                    a.max(b)
                };
                let lo = if self.contains_phase(-FRAC_PI_2 - shift) {
                    -1.0
                } else {
                    a.min(b)
                };
                let w = widen(lo, hi);
                Interval::new(w.lo.max(-1.0), w.hi.min(1.0))
            }
            Func::Tan => {
                // Increasing between the poles at π/2 + πk.
                if entire || self.hi - self.lo >= PI {
                    return Self::ENTIRE;
                }
                let k = ((self.lo - FRAC_PI_2) / PI).ceil();
                if FRAC_PI_2 + k * PI <= self.hi {
                    return Self::ENTIRE;
                }
                self.monotone(f64::tan, true)
            }
            Func::Asin | Func::Acos => {
                if self.lo < -1.0 || self.hi > 1.0 {
                    return Self::ENTIRE;
                }
                self.monotone(
                    if f == Func::Asin {
                        f64::asin
                    } else {
                        f64::acos
                    },
                    f == Func::Asin,
                )
            }
            Func::Atan => self.monotone(f64::atan, true),
            Func::Sinh => self.monotone(f64::sinh, true),
            Func::Tanh => {
                let r = self.monotone(f64::tanh, true);
                Interval::new(r.lo.max(-1.0), r.hi.min(1.0))
            }
            Func::Cosh => {
                let (a, b) = (self.lo.cosh(), self.hi.cosh());
                let lo = if self.contains(0.0) { 1.0 } else { a.min(b) };
                widen(lo, a.max(b)).sanitize()
            }
            Func::Exp => {
                let r = self.monotone(f64::exp, true);
                Interval::new(r.lo.max(0.0), r.hi)
            }
            Func::Ln => {
                if self.lo <= 0.0 {
                    return Self::ENTIRE;
                }
                self.monotone(f64::ln, true)
            }
            Func::Sqrt => {
                if self.lo < 0.0 {
                    return Self::ENTIRE;
                }
                let r = self.monotone(f64::sqrt, true);
                Interval::new(r.lo.max(0.0), r.hi)
            }
            Func::Abs => {
                if self.contains(0.0) {
                    Interval::new(0.0, self.magnitude())
                } else {
                    Interval::new(self.lo.abs().min(self.hi.abs()), self.magnitude())
                }
            }
            Func::Sign => Interval::new(Func::Sign.apply(self.lo), Func::Sign.apply(self.hi)),
        }
    }
}

/// Evaluates `id` over the box `vars` (one interval per graph variable).
pub fn eval(
    graph: &Graph,
    id: Id,
    vars: &[Interval],
    memo: &mut Vec<Option<Interval>>,
) -> Interval {
    if memo.len() < graph.len() {
        memo.resize(graph.len(), None);
    }
    if let Some(v) = memo[id as usize] {
        return v;
    }
    let mut x = |a: Id| eval(graph, a, vars, memo);
    let v = match graph.node(id) {
        Node::Const(c) => Interval::point(c),
        Node::Var(k) => vars[k as usize],
        Node::Neg(a) => x(a).neg(),
        Node::Add(a, b) => {
            let l = x(a);
            l.add(x(b))
        }
        Node::Sub(a, b) => {
            let l = x(a);
            l.sub(x(b))
        }
        Node::Mul(a, b) => {
            let l = x(a);
            l.mul(x(b))
        }
        Node::Div(a, b) => {
            let l = x(a);
            l.div(x(b))
        }
        Node::Pow(a, b) => {
            let l = x(a);
            l.pow(x(b))
        }
        Node::Powi(a, k) => x(a).powi(k),
        Node::Call(f, a) => x(a).call(f),
    };
    memo[id as usize] = Some(v);
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every sampled value of f over [lo, hi] lies in the interval result.
    fn encloses(f: Func, lo: f64, hi: f64) {
        let r = Interval::new(lo, hi).call(f);
        for i in 0..=1000 {
            let x = lo + (hi - lo) * i as f64 / 1000.0;
            let v = f.apply(x);
            assert!(
                r.contains(v),
                "{f:?}([{lo}, {hi}]) = {r:?} misses f({x}) = {v}"
            );
        }
    }

    #[test]
    fn function_enclosures_hold() {
        for f in Func::ALL {
            for (lo, hi) in [
                (-3.2, 3.2),
                (0.1, 0.2),
                (1.4, 1.8),
                (-0.5, 0.25),
                (2.0, 7.0),
            ] {
                let domain_ok = match f {
                    Func::Asin | Func::Acos => lo >= -1.0 && hi <= 1.0,
                    Func::Ln | Func::Sqrt => lo > 0.0,
                    _ => true,
                };
                if domain_ok {
                    encloses(f, lo, hi);
                }
            }
        }
        assert_eq!(Interval::ENTIRE.call(Func::Sin), Interval::new(-1.0, 1.0));
        assert_eq!(Interval::ENTIRE.call(Func::Cos), Interval::new(-1.0, 1.0));
        assert_eq!(Interval::new(1.0, 2.0).call(Func::Tan), Interval::ENTIRE);
    }

    #[test]
    fn cos_near_its_maximum_reaches_one() {
        let r = Interval::new(-0.1, 0.1).call(Func::Cos);
        assert_eq!(r.hi, 1.0);
        assert!(r.lo <= 0.1f64.cos());
    }

    #[test]
    fn arithmetic_is_outward_rounded() {
        let a = Interval::point(0.1);
        let s = a.add(Interval::point(0.2));
        assert!(s.lo < 0.1 + 0.2 && s.hi > 0.1 + 0.2);
        let p = Interval::new(-2.0, 3.0).mul(Interval::new(-5.0, 1.0));
        assert!(p.lo <= -15.0 && p.hi >= 10.0);
        assert_eq!(Interval::new(-1.0, 1.0).recip(), Interval::ENTIRE);
        assert!(Interval::point(0.0).mul(Interval::ENTIRE).magnitude() < 1e-300);
        let sq = Interval::new(-2.0, 1.0).powi(2);
        assert!(sq.lo <= 0.0 && sq.hi >= 4.0);
    }
}
