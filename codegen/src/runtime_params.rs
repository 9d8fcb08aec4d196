//! The run-time parameter types of the emitted module, `Params` and `FloatingParams`: each
//! constructor validates its inputs and computes every parameter-only constant once, so a
//! dynamics call costs what a baked call costs plus loads.

use crate::EmitError;
use crate::value::lit;
use models::Derivation;
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;
use symbolic::expr::{ExprId, Node, Pool, Program};
use symbolic::mechanics::floating::FloatingDynamics;
use symbolic::{Series, Symbol};

/// The parameter-only expressions of `Params::new`, built in one pool so that the
/// sub-sums they share (suffix masses, moment sums) are bound once: without this the
/// constructor of a 16-link chain is hundreds of thousands of lines and exhausts the
/// compiler's memory.
struct ParamExprs<'a> {
    pool: Pool,
    names: &'a HashMap<Symbol, TokenStream>,
    roots: Vec<ExprId>,
}

impl<'a> ParamExprs<'a> {
    fn new(names: &'a HashMap<Symbol, TokenStream>) -> Self {
        ParamExprs {
            pool: Pool::new(),
            names,
            roots: Vec::new(),
        }
    }

    /// Adds `s` and returns its output index.
    fn push(&mut self, s: &Series) -> usize {
        let id = self.pool.from_series(s);
        self.roots.push(id);
        self.roots.len() - 1
    }

    /// `let` bindings of the shared subexpressions (`pk0`, `pk1`, …, in dependency order)
    /// and the tokens of every output, in push order.
    fn finish(self) -> Result<(TokenStream, Vec<TokenStream>), EmitError> {
        let program = Program::new(&self.pool, &self.roots);
        let mut bound: HashMap<ExprId, TokenStream> = HashMap::new();
        let mut lets = Vec::new();
        for (k, &id) in program.temporaries.iter().enumerate() {
            let body = without_outer_parens(node_tokens(&self.pool, id, self.names, &bound)?);
            let name = format_ident!("pk{}", k);
            lets.push(quote!(let #name = #body;));
            bound.insert(id, quote!(#name));
        }
        let outputs = self
            .roots
            .iter()
            .map(|&id| match bound.get(&id) {
                Some(name) => Ok(name.clone()),
                None => node_tokens(&self.pool, id, self.names, &bound),
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok((quote!(#(#lets)*), outputs))
    }
}

/// `tokens` without one enclosing pair of parentheses, if that is all it is: a `let`
/// initializer needs none (`let pk0 = (a + b);` draws `unused_parens`).
fn without_outer_parens(tokens: TokenStream) -> TokenStream {
    let mut trees = tokens.clone().into_iter();
    match (trees.next(), trees.next()) {
        (Some(proc_macro2::TokenTree::Group(g)), None)
            if g.delimiter() == proc_macro2::Delimiter::Parenthesis =>
        {
            g.stream()
        }
        _ => tokens,
    }
}

fn node_tokens(
    pool: &Pool,
    id: ExprId,
    names: &HashMap<Symbol, TokenStream>,
    bound: &HashMap<ExprId, TokenStream>,
) -> Result<TokenStream, EmitError> {
    let rec = |c: ExprId| match bound.get(&c) {
        Some(name) => Ok(name.clone()),
        None => node_tokens(pool, c, names, bound),
    };
    Ok(match pool.node(id) {
        Node::Const(b) => {
            let v = f64::from_bits(*b);
            let lit = Literal::f64_unsuffixed(v.abs());
            if v < 0.0 {
                quote!((-#lit))
            } else {
                quote!(#lit)
            }
        }
        Node::Symbol(s) => names.get(s).cloned().ok_or_else(|| {
            EmitError::Derivation(format!("unexpected symbol {s} in a parameter expression"))
        })?,
        Node::Add(v) => {
            let parts = v.iter().map(|&c| rec(c)).collect::<Result<Vec<_>, _>>()?;
            quote!((#(#parts)+*))
        }
        Node::Mul(v) => {
            let parts = v.iter().map(|&c| rec(c)).collect::<Result<Vec<_>, _>>()?;
            let mut it = parts.into_iter();
            let first = it.next().expect("a product has operands");
            it.fold(first, |acc, t| quote!(#acc * #t))
        }
        Node::Neg(a) => {
            let a = rec(*a)?;
            quote!((-#a))
        }
        Node::Div(a, b) => {
            let (a, b) = (rec(*a)?, rec(*b)?);
            quote!((#a / #b))
        }
        Node::Sqrt(_) | Node::Trig(_) => {
            return Err(EmitError::Derivation(
                "a parameter expression depends on the joint state".into(),
            ));
        }
    })
}

/// The run-time `Params` type with its constructor (the link and moment types and the
/// validation are the `dynamics` crate's, at `support`).
pub(crate) fn runtime_params(
    d: &Derivation,
    n: usize,
    support: &TokenStream,
    general: &[crate::general::Constant],
) -> Result<TokenStream, EmitError> {
    let names = parameter_names(d, n);
    // Every table entry goes into one pool; the outputs come back in push order.
    let mut exprs = ParamExprs::new(&names);
    let mut mu_index = Vec::new();
    for l in 0..n {
        for k in 0..n {
            mu_index.push((l != k).then(|| exprs.push(&d.absolute.mu[(l, k)])));
        }
    }
    let diag_index: Vec<usize> = d.absolute.diagonal.iter().map(|s| exprs.push(s)).collect();
    // Only the absolute-angle EBT tables are expressions: their relative-angle forms,
    // Λ = Tᵀ Λ^θ T, Ω = Tᵀ Ω^θ, E = Tᵀ E^θ, are suffix sums of them (computed below),
    // where as expressions they would grow as N⁴.
    let table_index = [
        &d.hydro_theta.lambda,
        &d.hydro_theta.omega,
        &d.hydro_theta.stiffness,
    ]
    .map(|m| {
        (0..n * n)
            .map(|ij| exprs.push(&m[(ij / n, ij % n)]))
            .collect::<Vec<_>>()
    });
    let general_index: Vec<usize> = general.iter().map(|c| exprs.push(&c.series)).collect();
    let (param_lets, out) = exprs.finish()?;
    let general_values: Vec<TokenStream> = general_index.iter().map(|&i| out[i].clone()).collect();
    let k = lit(general.len());
    let (general_field, general_let, general_init, general_allow) = if general.is_empty() {
        (quote!(), quote!(), quote!(), quote!())
    } else {
        (
            quote! {
                /// The constants of the general-path functions (parameter-only series).
                general: [f64; #k],
            },
            quote! {
                let general: [f64; #k] = [#(#general_values),*];
            },
            quote!(general,),
            // Call-site spans: see the general functions' `possible_missing_comma` note.
            // The products of the `general` array's entries draw it too, and clippy's
            // early lint pass honours the allowance on the function, not on the `let`.
            quote!(#[allow(clippy::possible_missing_comma)]),
        )
    };
    let rows = |entries: Vec<TokenStream>| -> TokenStream {
        let rows = entries.chunks(n).map(|r| quote!([#(#r),*]));
        quote!([#(#rows),*])
    };
    let mu = rows(
        mu_index
            .iter()
            .map(|i| i.map_or_else(|| quote!(0.0), |i| out[i].clone()))
            .collect(),
    );
    let diag: Vec<TokenStream> = diag_index.iter().map(|&i| out[i].clone()).collect();
    let [lambda_theta, omega_theta, stiffness_theta] =
        table_index.map(|t| rows(t.into_iter().map(|i| out[i].clone()).collect()));
    let (nl, n2l) = (lit(n), lit(2 * n));
    let relative = relative_tables(support, n);
    Ok(quote! {
        /// A validated parameter set with every parameter-only constant precomputed,
        /// so each dynamics call costs what a baked call costs plus loads.
        #[derive(Debug, Clone, PartialEq)]
        pub struct Params {
            mu: [[f64; #nl]; #nl],
            diagonal: [f64; #nl],
            lambda: [[f64; #nl]; #nl],
            omega: [[f64; #nl]; #nl],
            stiffness: [[f64; #nl]; #nl],
            lambda_theta: [[f64; #nl]; #nl],
            omega_theta: [[f64; #nl]; #nl],
            stiffness_theta: [[f64; #nl]; #nl],
            mass_linear: [[f64; #nl]; #nl],
            a: [[f64; #n2l]; #n2l],
            b: [[f64; #nl]; #n2l],
            #general_field
        }

        impl Params {
            /// Validates the links, their added-mass moments and the swimming speed U (m/s)
            /// and precomputes μ, Λ, Ω, E (also in the absolute-angle form of forward
            /// dynamics), M and (A, B).
            ///
            /// # Errors
            ///
            /// The first invalid value (the `validate` of the `dynamics` interface, naming
            /// the link, field and value), `OffLineCentroid` for a link whose centroid lies off
            /// its line (this module carries centroids on the lines only), or
            /// `MassNotPositiveDefinite` when M = Λ + H(0) is not positive definite.
            #general_allow
            pub fn new(links: &[#support::Link; #nl], moments: &[#support::Moments; #nl], speed: f64) -> Result<Params, #support::ParamsError> {
                #support::validate(links, moments, speed)?;
                #support::validate_on_line(links)?;
                #param_lets
                #general_let
                let mu: [[f64; #nl]; #nl] = #mu;
                let diagonal: [f64; #nl] = [#(#diag),*];
                let lambda_theta: [[f64; #nl]; #nl] = #lambda_theta;
                let omega_theta: [[f64; #nl]; #nl] = #omega_theta;
                let stiffness_theta: [[f64; #nl]; #nl] = #stiffness_theta;
                #relative
                Ok(Params { mu, diagonal, lambda, omega, stiffness, lambda_theta, omega_theta, stiffness_theta, mass_linear, a, b, #general_init })
            }
        }

        /// Square root by Newton's iteration from a bit-level initial guess, so the
        /// constructor needs no `std` (accurate to the last bit after the final steps).
        fn sqrt(x: f64) -> f64 {
            let mut r = f64::from_bits((x.to_bits() >> 1) + (1023_u64 << 51));
            for _ in 0..8 {
                r = 0.5 * (r + x / r);
            }
            r
        }
    })
}

/// The emitted names of the chain's parameter symbols in `Params::new`: `links[i].mass`
/// and so on, `moments[k].m0` and so on, and `speed`.
fn parameter_names(d: &Derivation, n: usize) -> HashMap<Symbol, TokenStream> {
    let mut names: HashMap<Symbol, TokenStream> = HashMap::new();
    for chain in [&d.chain, &d.absolute.chain] {
        for i in 0..n {
            let il = lit(i);
            names.insert(chain.mass[i], quote!(links[#il].mass));
            names.insert(chain.inertia[i], quote!(links[#il].inertia));
            names.insert(chain.length[i], quote!(links[#il].length));
            names.insert(chain.centroid[i], quote!(links[#il].centroid));
        }
    }
    let h = &d.hydro.symbols;
    for k in 0..n {
        let kl = lit(k);
        names.insert(h.moment0[k], quote!(moments[#kl].m0));
        names.insert(h.moment1[k], quote!(moments[#kl].m1));
        names.insert(h.moment2[k], quote!(moments[#kl].m2));
        names.insert(h.start[k], quote!(moments[#kl].start));
        names.insert(h.end[k], quote!(moments[#kl].end));
    }
    names.insert(h.speed, quote!(speed));
    names
}

/// The statements of `Params::new` after the absolute-angle tables: Λ, Ω and E back in
/// relative angles, M = Λ + H(0), its Cholesky factor (refusing an M that is not positive
/// definite) and the state space (A, B).
fn relative_tables(support: &TokenStream, n: usize) -> TokenStream {
    let (nl, n2l) = (lit(n), lit(2 * n));
    quote! {
        // Back to relative angles (θ = T q, T lower triangular of ones):
        // (Tᵀ X)_ij = Σ_(l≥i) X_lj and (X T)_ij = Σ_(k≥j) X_ik, as suffix sums.
        let rows_summed = |x: [[f64; #nl]; #nl]| {
            let mut y = x;
            for i in (0..#nl - 1).rev() {
                for j in 0..#nl {
                    y[i][j] += y[i + 1][j];
                }
            }
            y
        };
        let columns_summed = |x: [[f64; #nl]; #nl]| {
            let mut y = x;
            for row in &mut y {
                for j in (0..#nl - 1).rev() {
                    row[j] += row[j + 1];
                }
            }
            y
        };
        let lambda = columns_summed(rows_summed(lambda_theta));
        let omega = rows_summed(omega_theta);
        let stiffness = rows_summed(stiffness_theta);
        // M = Λ + H(0) = Tᵀ (Λ^θ + M^θ(0)) T, with M^θ(0) the diagonal and μ.
        let mut mass_theta = lambda_theta;
        for (l, row) in mass_theta.iter_mut().enumerate() {
            for (k, m) in row.iter_mut().enumerate() {
                *m += if l == k { diagonal[l] } else { mu[l][k] };
            }
        }
        let mass_linear = columns_summed(rows_summed(mass_theta));
        // Cholesky factor of M, then A = [[0, I], [−M⁻¹E, −M⁻¹Ω]], B = [0; M⁻¹].
        let mut chol = [[0.0; #nl]; #nl];
        for j in 0..#nl {
            let mut d = mass_linear[j][j];
            for k in 0..j {
                d -= chol[j][k] * chol[j][k];
            }
            if !(d > 0.0) || !d.is_finite() {
                return Err(#support::ParamsError::MassNotPositiveDefinite);
            }
            let d = sqrt(d);
            chol[j][j] = d;
            for i in j + 1..#nl {
                let mut s = mass_linear[i][j];
                for k in 0..j {
                    s -= chol[i][k] * chol[j][k];
                }
                chol[i][j] = s / d;
            }
        }
        let solve = |rhs: [f64; #nl]| -> [f64; #nl] {
            let mut y = rhs;
            for i in 0..#nl {
                for k in 0..i {
                    y[i] -= chol[i][k] * y[k];
                }
                y[i] /= chol[i][i];
            }
            for i in (0..#nl).rev() {
                for k in i + 1..#nl {
                    y[i] -= chol[k][i] * y[k];
                }
                y[i] /= chol[i][i];
            }
            y
        };
        let mut a = [[0.0; #n2l]; #n2l];
        let mut b = [[0.0; #nl]; #n2l];
        for j in 0..#nl {
            a[j][#nl + j] = 1.0;
            let mut unit = [0.0; #nl];
            unit[j] = 1.0;
            let col_b = solve(unit);
            let col_e = solve(core::array::from_fn(|i| stiffness[i][j]));
            let col_o = solve(core::array::from_fn(|i| omega[i][j]));
            for i in 0..#nl {
                b[#nl + i][j] = col_b[i];
                a[#nl + i][j] = -col_e[i];
                a[#nl + i][#nl + j] = -col_o[i];
            }
        }
    }
}

/// The run-time `FloatingParams` type: the floating-base functions' constants, computed by
/// its constructor from a forebody and the links, and the functions as its methods.
pub(crate) fn floating_params(
    fd: &FloatingDynamics,
    support: &TokenStream,
    general: &[crate::general::Constant],
    items: &[TokenStream],
) -> Result<TokenStream, EmitError> {
    let chain = &fd.chain;
    let n = chain.links();
    let mut names: HashMap<Symbol, TokenStream> = HashMap::new();
    for i in 0..n {
        let il = lit(i);
        names.insert(chain.tail.mass[i], quote!(links[#il].mass));
        names.insert(chain.tail.inertia[i], quote!(links[#il].inertia));
        names.insert(chain.tail.length[i], quote!(links[#il].length));
        names.insert(chain.tail.centroid[i], quote!(links[#il].centroid));
    }
    names.insert(chain.mass, quote!(forebody.mass));
    names.insert(chain.inertia, quote!(forebody.inertia));
    names.insert(chain.centroid, quote!(forebody.centroid));
    let mut exprs = ParamExprs::new(&names);
    let index: Vec<usize> = general.iter().map(|c| exprs.push(&c.series)).collect();
    let (lets, out) = exprs.finish()?;
    let values = index.iter().map(|&i| out[i].clone());
    let (k, nl) = (lit(general.len()), lit(n));
    Ok(quote! {
        /// The floating-base model's parameters (docs/model.md §11.6): every parameter-only
        /// constant of H_f and c_f, computed once from the forebody and the links.
        #[derive(Debug, Clone, PartialEq)]
        pub struct FloatingParams {
            general: [f64; #k],
        }

        impl FloatingParams {
            /// Validates the forebody and the links (SI) and precomputes the constants.
            ///
            /// # Errors
            ///
            /// The first invalid value, naming its field: the forebody's
            /// (`validate_forebody` of the `dynamics` interface), then the links', then
            /// `OffLineCentroid` for a link whose centroid lies off its line (this module
            /// carries centroids on the lines only).
            pub fn new(forebody: &#support::Forebody, links: &[#support::Link; #nl]) -> Result<FloatingParams, #support::ParamsError> {
                #support::validate_forebody(forebody)?;
                // The links' ranges; the rigid floating base has no water, so no added-mass
                // moments or speed to check.
                #support::validate(links, &[#support::Moments::default(); #nl], 0.0)?;
                #support::validate_on_line(links)?;
                #lets
                // Call-site spans: see the general functions' `possible_missing_comma` note.
                #[allow(clippy::possible_missing_comma)]
                let general: [f64; #k] = [#(#values),*];
                Ok(FloatingParams { general })
            }

            #(#items)*
        }
    })
}
