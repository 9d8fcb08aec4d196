//! A hash-consed expression DAG for evaluation, common-subexpression elimination and
//! code emission.
//!
//! Conversion goes one way, from the canonical [`Series`] to the DAG, where the
//! series' sums of products are factored (terms grouped by trigonometric factor, then
//! a greedy Horner scheme over the symbols). Every node is stored once in a [`Pool`]:
//! building the same subexpression twice returns the same [`ExprId`], so sharing is
//! structural and [`Program::new`] only has to count uses to find what to bind once.

use crate::atom::{Monomial, Symbol, Trig};
use crate::coeff::Coeff;
use crate::print::{Syntax, latex_symbol};
use crate::series::Series;
use std::collections::HashMap;
use std::fmt::Write;

/// Handle of a node in a [`Pool`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub struct ExprId(u32);

impl ExprId {
    /// The node's index in its pool (nodes are in creation order, children first).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One node of the DAG.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// A numeric constant (stored by bit pattern so nodes hash; never NaN).
    Const(u64),
    /// A symbol: a parameter, rate or acceleration.
    Symbol(Symbol),
    /// cos or sin of an integer combination of joint angles (never [`Trig::One`]).
    Trig(Trig),
    /// Sum of two or more operands, sorted.
    Add(Box<[ExprId]>),
    /// Product of two or more operands, sorted.
    Mul(Box<[ExprId]>),
    /// Negation.
    Neg(ExprId),
    /// Quotient.
    Div(ExprId, ExprId),
    /// Square root.
    Sqrt(ExprId),
}

impl Node {
    /// The node's operands, in order.
    pub fn operands(&self) -> Vec<ExprId> {
        match self {
            Node::Add(v) | Node::Mul(v) => v.to_vec(),
            Node::Neg(a) | Node::Sqrt(a) => vec![*a],
            Node::Div(a, b) => vec![*a, *b],
            Node::Const(_) | Node::Symbol(_) | Node::Trig(_) => Vec::new(),
        }
    }
}

/// One polynomial term: coefficient and (symbol, exponent) factors.
type PolyTerm = (f64, Vec<(Symbol, u32)>);

/// An arena of hash-consed nodes.
#[derive(Default, Debug, Clone)]
pub struct Pool {
    nodes: Vec<Node>,
    index: HashMap<Node, ExprId>,
}

impl Pool {
    /// An empty pool.
    pub fn new() -> Pool {
        Pool::default()
    }

    /// The node behind `id`.
    pub fn node(&self, id: ExprId) -> &Node {
        &self.nodes[id.index()]
    }

    /// Number of distinct nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the pool is empty.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    fn intern(&mut self, node: Node) -> ExprId {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = ExprId(u32::try_from(self.nodes.len()).expect("expression pool exhausted"));
        self.nodes.push(node.clone());
        self.index.insert(node, id);
        id
    }

    /// The constant `v` (must be finite). −0 is normalized to 0.
    #[track_caller]
    pub fn constant(&mut self, v: f64) -> ExprId {
        assert!(v.is_finite(), "non-finite constant in an expression");
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// The value of a constant node, if it is one.
    pub fn as_constant(&self, id: ExprId) -> Option<f64> {
        match self.node(id) {
            Node::Const(b) => Some(f64::from_bits(*b)),
            _ => None,
        }
    }

    /// The symbol `s`.
    pub fn symbol(&mut self, s: Symbol) -> ExprId {
        self.intern(Node::Symbol(s))
    }

    /// The trigonometric factor `t` (1 becomes the constant 1).
    pub fn trig(&mut self, t: Trig) -> ExprId {
        match t {
            Trig::One => self.constant(1.0),
            t => self.intern(Node::Trig(t)),
        }
    }

    /// Sum, with constants folded, zeros dropped and nested sums flattened.
    pub fn add(&mut self, terms: Vec<ExprId>) -> ExprId {
        let mut flat = Vec::with_capacity(terms.len());
        let mut c = 0.0;
        for t in terms {
            match self.node(t).clone() {
                Node::Const(b) => c += f64::from_bits(b),
                Node::Add(v) => flat.extend(v.iter().copied()),
                _ => flat.push(t),
            }
        }
        if c != 0.0 {
            flat.push(self.constant(c));
        }
        match flat.len() {
            0 => self.constant(0.0),
            1 => flat[0],
            _ => {
                flat.sort();
                self.intern(Node::Add(flat.into()))
            }
        }
    }

    /// Product, with constants folded (a zero factor gives zero), ones dropped, a −1
    /// factor turned into a negation, and nested products flattened.
    pub fn mul(&mut self, factors: Vec<ExprId>) -> ExprId {
        let mut flat = Vec::with_capacity(factors.len());
        let mut c = 1.0;
        let mut negate = false;
        for f in factors {
            match self.node(f).clone() {
                Node::Const(b) => c *= f64::from_bits(b),
                Node::Mul(v) => flat.extend(v.iter().copied()),
                Node::Neg(a) => {
                    negate = !negate;
                    flat.push(a);
                }
                _ => flat.push(f),
            }
        }
        if c == 0.0 {
            return self.constant(0.0);
        }
        if c < 0.0 {
            negate = !negate;
            c = -c;
        }
        if c != 1.0 {
            flat.push(self.constant(c));
        }
        let p = match flat.len() {
            0 => self.constant(1.0),
            1 => flat[0],
            _ => {
                flat.sort();
                self.intern(Node::Mul(flat.into()))
            }
        };
        if negate { self.neg(p) } else { p }
    }

    /// Negation (double negation and constants folded).
    pub fn neg(&mut self, a: ExprId) -> ExprId {
        match self.node(a).clone() {
            Node::Neg(x) => x,
            Node::Const(b) => self.constant(-f64::from_bits(b)),
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// Difference `a − b`.
    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let nb = self.neg(b);
        self.add(vec![a, nb])
    }

    /// Quotient `a / b` (constants folded when both are constant).
    pub fn div(&mut self, a: ExprId, b: ExprId) -> ExprId {
        match (self.as_constant(a), self.as_constant(b)) {
            (Some(x), Some(y)) if y != 0.0 => self.constant(x / y),
            (_, Some(1.0)) => a,
            _ => self.intern(Node::Div(a, b)),
        }
    }

    /// Square root (folded for constants).
    pub fn sqrt(&mut self, a: ExprId) -> ExprId {
        match self.as_constant(a) {
            Some(x) if x >= 0.0 => self.constant(x.sqrt()),
            _ => self.intern(Node::Sqrt(a)),
        }
    }

    /// Converts a series into the DAG, factoring as it goes: terms are grouped by their
    /// trigonometric factor and each group's polynomial is factored greedily (the
    /// symbol occurring in most terms is pulled out first, recursively).
    pub fn from_series<C: Coeff>(&mut self, s: &Series<C>) -> ExprId {
        let mut groups: Vec<(Trig, Vec<PolyTerm>)> = Vec::new();
        for t in s.sorted_terms() {
            let entry = (t.coeff.to_f64(), t.mono.factors());
            match groups.iter_mut().find(|g| g.0 == t.trig) {
                Some(g) => g.1.push(entry),
                None => groups.push((t.trig, vec![entry])),
            }
        }
        let mut sum = Vec::new();
        for (trig, poly) in groups {
            let p = self.horner(poly);
            let tr = self.trig(trig);
            sum.push(self.mul(vec![p, tr]));
        }
        self.add(sum)
    }

    /// Greedy multivariate Horner factoring of Σ c_i Π s^e.
    fn horner(&mut self, terms: Vec<PolyTerm>) -> ExprId {
        if terms.is_empty() {
            return self.constant(0.0);
        }
        // Pull out a common numeric factor of magnitude when all coefficients share it.
        let mut counts: HashMap<Symbol, usize> = HashMap::new();
        for (_, f) in &terms {
            for (s, _) in f {
                *counts.entry(*s).or_default() += 1;
            }
        }
        let best = counts
            .iter()
            .filter(|&(_, &c)| c >= 2)
            .max_by(|a, b| a.1.cmp(b.1).then_with(|| b.0.name().cmp(&a.0.name())));
        let Some((&sym, _)) = best else {
            let parts = terms
                .into_iter()
                .map(|(c, f)| {
                    let mut fs = vec![self.constant(c)];
                    for (s, e) in f {
                        let x = self.symbol(s);
                        fs.extend(std::iter::repeat_n(x, e as usize));
                    }
                    self.mul(fs)
                })
                .collect();
            return self.add(parts);
        };
        let (with, without): (Vec<_>, Vec<_>) = terms
            .into_iter()
            .partition(|(_, f)| f.iter().any(|(s, _)| *s == sym));
        let reduced = with
            .into_iter()
            .map(|(c, f)| {
                let f: Vec<(Symbol, u32)> = f
                    .into_iter()
                    .filter_map(|(s, e)| {
                        if s == sym {
                            (e > 1).then_some((s, e - 1))
                        } else {
                            Some((s, e))
                        }
                    })
                    .collect();
                (c, f)
            })
            .collect();
        let inner = self.horner(reduced);
        let x = self.symbol(sym);
        let factored = self.mul(vec![x, inner]);
        if without.is_empty() {
            factored
        } else {
            let rest = self.horner(without);
            self.add(vec![factored, rest])
        }
    }

    /// Evaluates `id` at joint angles `q` (rad) with symbol values from `value_of`.
    pub fn eval(&self, id: ExprId, q: &[f64], value_of: &dyn Fn(Symbol) -> f64) -> f64 {
        let mut memo: HashMap<ExprId, f64> = HashMap::new();
        self.eval_memo(id, q, value_of, &mut memo)
    }

    fn eval_memo(
        &self,
        id: ExprId,
        q: &[f64],
        v: &dyn Fn(Symbol) -> f64,
        memo: &mut HashMap<ExprId, f64>,
    ) -> f64 {
        if let Some(&x) = memo.get(&id) {
            return x;
        }
        let x = match self.node(id) {
            Node::Const(b) => f64::from_bits(*b),
            Node::Symbol(s) => v(*s),
            Node::Trig(t) => t.eval(q),
            Node::Add(xs) => xs.iter().map(|&c| self.eval_memo(c, q, v, memo)).sum(),
            Node::Mul(xs) => xs.iter().map(|&c| self.eval_memo(c, q, v, memo)).product(),
            Node::Neg(a) => -self.eval_memo(*a, q, v, memo),
            Node::Div(a, b) => self.eval_memo(*a, q, v, memo) / self.eval_memo(*b, q, v, memo),
            Node::Sqrt(a) => self.eval_memo(*a, q, v, memo).sqrt(),
        };
        memo.insert(id, x);
        x
    }
}

/// Floating-point operation counts of straight-line code (subtractions count as
/// additions, negations are free, every sin or cos call counts once).
#[derive(Clone, Copy, Default, PartialEq, Eq, Debug)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Square roots.
    pub sqrt: usize,
    /// sin and cos evaluations.
    pub trig: usize,
}

impl std::ops::Add for OpCount {
    type Output = OpCount;
    fn add(self, o: OpCount) -> OpCount {
        OpCount {
            add: self.add + o.add,
            mul: self.mul + o.mul,
            div: self.div + o.div,
            sqrt: self.sqrt + o.sqrt,
            trig: self.trig + o.trig,
        }
    }
}

/// Straight-line code for a set of output expressions with common subexpressions
/// bound once: every non-leaf node used more than once becomes a temporary,
/// assigned in dependency order before its first use.
#[derive(Clone, Debug)]
pub struct Program {
    /// Nodes bound to temporaries, in evaluation order.
    pub temporaries: Vec<ExprId>,
    /// The output expressions.
    pub outputs: Vec<ExprId>,
}

impl Program {
    /// Plans the evaluation of `outputs` in `pool`.
    pub fn new(pool: &Pool, outputs: &[ExprId]) -> Program {
        let mut uses: HashMap<ExprId, usize> = HashMap::new();
        let mut seen: std::collections::HashSet<ExprId> = std::collections::HashSet::new();
        let mut stack: Vec<ExprId> = outputs.to_vec();
        while let Some(id) = stack.pop() {
            if !seen.insert(id) {
                continue;
            }
            for c in pool.node(id).operands() {
                *uses.entry(c).or_default() += 1;
                stack.push(c);
            }
        }
        let mut temporaries: Vec<ExprId> = seen
            .iter()
            .copied()
            .filter(|id| {
                uses.get(id).copied().unwrap_or(0) > 1
                    && !matches!(
                        pool.node(*id),
                        Node::Const(_) | Node::Symbol(_) | Node::Neg(_)
                    )
            })
            .collect();
        // Children are created before parents, so pool order is a topological order.
        temporaries.sort();
        Program {
            temporaries,
            outputs: outputs.to_vec(),
        }
    }

    /// Operation counts of the program: each temporary and each output evaluated once,
    /// with temporaries and leaves free to reuse. Trigonometric leaves count one call
    /// each (the emitter may do better with angle-addition recurrences).
    pub fn op_count(&self, pool: &Pool) -> OpCount {
        let bound: std::collections::HashSet<ExprId> = self.temporaries.iter().copied().collect();
        let mut counted: std::collections::HashSet<ExprId> = std::collections::HashSet::new();
        let mut total = OpCount::default();
        let mut trigs: std::collections::HashSet<ExprId> = std::collections::HashSet::new();
        fn walk(
            pool: &Pool,
            id: ExprId,
            top: bool,
            bound: &std::collections::HashSet<ExprId>,
            counted: &mut std::collections::HashSet<ExprId>,
            trigs: &mut std::collections::HashSet<ExprId>,
            total: &mut OpCount,
        ) {
            if !top && bound.contains(&id) {
                return;
            }
            if top && !counted.insert(id) {
                return;
            }
            let node = pool.node(id);
            match node {
                Node::Add(v) => total.add += v.len() - 1,
                Node::Mul(v) => total.mul += v.len() - 1,
                Node::Div(..) => total.div += 1,
                Node::Sqrt(_) => total.sqrt += 1,
                Node::Trig(_) => {
                    trigs.insert(id);
                }
                _ => {}
            }
            for c in node.operands() {
                walk(pool, c, false, bound, counted, trigs, total);
            }
        }
        for &t in &self.temporaries {
            walk(pool, t, true, &bound, &mut counted, &mut trigs, &mut total);
        }
        for &o in &self.outputs {
            walk(pool, o, true, &bound, &mut counted, &mut trigs, &mut total);
        }
        total.trig = trigs.len();
        total
    }

    /// Renders the program as a sequence of assignments `t0 = …` followed by the outputs
    /// `out0 = …`, in plain text or LaTeX.
    pub fn render(&self, pool: &Pool, syntax: Syntax) -> String {
        let names: HashMap<ExprId, String> = self
            .temporaries
            .iter()
            .enumerate()
            .map(|(i, &id)| (id, format!("t{i}")))
            .collect();
        let mut out = String::new();
        for (i, &t) in self.temporaries.iter().enumerate() {
            let _ = writeln!(out, "t{i} = {}", render_node(pool, t, &names, syntax, true));
        }
        for (i, &o) in self.outputs.iter().enumerate() {
            let _ = writeln!(
                out,
                "out{i} = {}",
                render_node(pool, o, &names, syntax, true)
            );
        }
        out
    }
}

fn render_node(
    pool: &Pool,
    id: ExprId,
    names: &HashMap<ExprId, String>,
    syntax: Syntax,
    top: bool,
) -> String {
    if !top && let Some(n) = names.get(&id) {
        return n.clone();
    }
    let r = |c: ExprId| render_node(pool, c, names, syntax, false);
    match pool.node(id) {
        Node::Const(b) => format!("{}", f64::from_bits(*b)),
        Node::Symbol(s) => match syntax {
            Syntax::Text => s.name(),
            Syntax::Latex => latex_symbol(&s.name()),
        },
        Node::Trig(t) => {
            let s = Series::<f64>::term(1.0, Monomial::ONE, *t);
            crate::print::render(&s, syntax)
        }
        Node::Add(v) => format!(
            "({})",
            v.iter().map(|&c| r(c)).collect::<Vec<_>>().join(" + ")
        ),
        Node::Mul(v) => {
            let sep = if syntax == Syntax::Text {
                "*"
            } else {
                r" \cdot "
            };
            v.iter().map(|&c| r(c)).collect::<Vec<_>>().join(sep)
        }
        Node::Neg(a) => format!("(-{})", r(*a)),
        Node::Div(a, b) => match syntax {
            Syntax::Text => format!("({} / {})", r(*a), r(*b)),
            Syntax::Latex => format!(r"\frac{{{}}}{{{}}}", r(*a), r(*b)),
        },
        Node::Sqrt(a) => match syntax {
            Syntax::Text => format!("sqrt({})", r(*a)),
            Syntax::Latex => format!(r"\sqrt{{{}}}", r(*a)),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Rational;

    #[test]
    fn hash_consing_shares_identical_subterms() {
        let mut p = Pool::new();
        let a = p.symbol(Symbol::new("a_expr"));
        let b = p.symbol(Symbol::new("b_expr"));
        let x = p.mul(vec![a, b]);
        let y = p.mul(vec![b, a]);
        assert_eq!(x, y);
        let before = p.len();
        let _ = p.add(vec![x, y]);
        assert_eq!(p.len(), before + 1);
    }

    #[test]
    fn series_to_dag_preserves_value_and_factors() {
        let (m, l, u) = (Symbol::new("m_e"), Symbol::new("l_e"), Symbol::new("u_e"));
        let sm = Series::<Rational>::symbol(m);
        let sl = Series::symbol(l);
        let su = Series::symbol(u);
        let s = &(&(&sm * &sl) * &Series::cos(&[1, 1]))
            + &(&(&sm * &su) + &(&sm * &sl).scale(Rational::new(3, 2)));
        let mut p = Pool::new();
        let e = p.from_series(&s);
        let val = |x: Symbol| {
            if x == m {
                2.0
            } else if x == l {
                0.3
            } else {
                -1.5
            }
        };
        let q = [0.4, -0.1];
        assert!((p.eval(e, &q, &val) - s.eval(&q, &val)).abs() < 1e-14);
    }

    #[test]
    fn program_binds_shared_nodes_once_and_counts_ops() {
        let mut p = Pool::new();
        let a = p.symbol(Symbol::new("a_prog"));
        let b = p.symbol(Symbol::new("b_prog"));
        let ab = p.add(vec![a, b]);
        let x = p.mul(vec![ab, ab]);
        let y = p.mul(vec![ab, a]);
        let prog = Program::new(&p, &[x, y]);
        assert_eq!(prog.temporaries, vec![ab]);
        let ops = prog.op_count(&p);
        assert_eq!(
            ops,
            OpCount {
                add: 1,
                mul: 2,
                ..OpCount::default()
            }
        );
        let text = prog.render(&p, Syntax::Text);
        assert!(text.starts_with("t0 = (a_prog + b_prog)"), "{text}");
    }
}
