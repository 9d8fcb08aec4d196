//! The complete derivation of an N-link chain and its listing: the centroid Jacobians
//! J_L(i) and J_A(i), the inertia tensor H, the Coriolis coefficients h_ijk, the
//! Coriolis vector c, and the elongated-body matrices Λ, Ω and E, printed as plain text,
//! LaTeX or JSON (what `fishdyn derive` writes).
//!
//! The listing streams: every series is written term by term into the output through one
//! [`Printer`], which ranks the atoms of the whole derivation once, so the document is
//! never held in memory and no term costs an allocation. With numbers bound
//! ([`Listing::bind`]) each series is folded to `f64` coefficients just before it is
//! written: its terms are visited in print order, each coefficient is multiplied by its
//! bound factors in symbol-name order, and the terms that fall together (same
//! trigonometric factor, same remaining monomial) are summed in print order, so the digits
//! depend on the series and the numbers only, never on the order in which the process
//! created its symbols and monomials.
//!
//! # Layout
//!
//! Text and LaTeX: a comment line with the description (`#` or `%`), then, for the
//! [`Quantity`]s selected, in the order of [`Quantity::ALL`], one line per entry. Matrix
//! entries that are zero are left out; so are the h_ijk that are structurally zero; the
//! N entries of c are always written. LaTeX lines are rows of one `align*` environment.
//!
//! JSON (feature `json`): one object with `description`, `links`, `parameters`
//! (`"symbolic"` or `"numeric"`) and the selected quantities twice, under `text` and
//! `latex`, keyed by [`Quantity::name`]: matrices as arrays of rows, J_L as one matrix per
//! link, c as an array, h as `{"i", "j", "k", "value"}` objects (1-based indices) for the
//! non-zero coefficients, every expression a string. Keys are in byte order (as
//! `serde_json` orders a `Value`), indented by two spaces, and a newline ends the output.

use super::chain::Chain;
use super::ebt::Hydrodynamics;
use super::lagrange;
use crate::atom::{Monomial, Symbol};
use crate::matrix::Matrix;
use crate::print::{Printer, Syntax};
use crate::rational::Rational;
use crate::series::{Series, Term};
use std::collections::HashMap;
use std::fmt;
use std::io;
use std::str::FromStr;
use thiserror::Error;

/// The quantities of the listing derived for one chain, with symbolic parameters: those
/// of a [`Selection`] only (h and c go through H and its gradient; the Coriolis matrix C
/// and the torques τ that [`Dynamics`](lagrange::Dynamics) also derives are not listed,
/// so not derived).
#[derive(Clone, Debug)]
pub struct Derivation {
    chain: Chain,
    selection: Selection,
    linear_jacobians: Option<Vec<Matrix<Series>>>,
    angular_jacobians: Option<Vec<Vec<Rational>>>,
    inertia: Option<Matrix<Series>>,
    coriolis_coefficients: Option<Vec<Series>>,
    coriolis: Option<Vec<Series>>,
    hydrodynamics: Option<Hydrodynamics>,
}

impl Derivation {
    /// Derives the quantities of `selection` for `chain`.
    ///
    /// ```
    /// use symbolic::mechanics::chain::Chain;
    /// use symbolic::mechanics::derivation::{Derivation, Selection};
    /// let d = Derivation::derive(&Chain::new(2).unwrap(), Selection::ALL);
    /// assert_eq!(d.inertia().unwrap()[(1, 1)].to_string(), "Ic2 + Lc2^2*m2");
    /// let only_h = Derivation::derive(&Chain::new(2).unwrap(), "H".parse().unwrap());
    /// assert!(only_h.coriolis().is_none());
    /// ```
    pub fn derive(chain: &Chain, selection: Selection) -> Derivation {
        let n = chain.links();
        let wants = |q| selection.contains(q);
        let (mut inertia, mut coriolis_coefficients, mut coriolis) = (None, None, None);
        if wants(Quantity::Inertia)
            || wants(Quantity::CoriolisCoefficients)
            || wants(Quantity::Coriolis)
        {
            let h = lagrange::inertia_tensor(chain);
            if wants(Quantity::CoriolisCoefficients) || wants(Quantity::Coriolis) {
                let coeffs = lagrange::coriolis_coefficients(&lagrange::inertia_gradient(&h));
                if wants(Quantity::Coriolis) {
                    coriolis = Some(lagrange::coriolis_vector(chain, &coeffs));
                }
                coriolis_coefficients = wants(Quantity::CoriolisCoefficients).then_some(coeffs);
            }
            inertia = wants(Quantity::Inertia).then_some(h);
        }
        let hydro = [Quantity::AddedMass, Quantity::Damping, Quantity::Stiffness];
        Derivation {
            chain: chain.clone(),
            selection,
            linear_jacobians: wants(Quantity::LinearJacobian)
                .then(|| (0..n).map(|i| chain.linear_jacobian(i)).collect()),
            angular_jacobians: wants(Quantity::AngularJacobian)
                .then(|| (0..n).map(|i| chain.angular_jacobian(i)).collect()),
            inertia,
            coriolis_coefficients,
            coriolis,
            hydrodynamics: hydro
                .into_iter()
                .any(wants)
                .then(|| Hydrodynamics::derive(chain)),
        }
    }

    /// The chain derived.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Number of links N.
    pub fn links(&self) -> usize {
        self.chain.links()
    }

    /// The quantities derived.
    pub fn selection(&self) -> Selection {
        self.selection
    }

    /// J_L(i) = ∂p_i/∂q for each link's centroid p_i, 2 × N (m/rad), if selected.
    pub fn linear_jacobians(&self) -> Option<&[Matrix<Series>]> {
        self.linear_jacobians.as_deref()
    }

    /// J_A(i) = ∂θ_i/∂q for each link's absolute angle θ_i, 1 × N, if selected.
    pub fn angular_jacobians(&self) -> Option<&[Vec<Rational>]> {
        self.angular_jacobians.as_deref()
    }

    /// The inertia tensor H(q), N × N (kg·m²), if selected.
    pub fn inertia(&self) -> Option<&Matrix<Series>> {
        self.inertia.as_ref()
    }

    /// h_ijk at `(i·N + j)·N + k` (kg·m², see [`lagrange::coriolis_coefficients`]), if
    /// selected.
    pub fn coriolis_coefficients(&self) -> Option<&[Series]> {
        self.coriolis_coefficients.as_deref()
    }

    /// c(q, q̇), N entries (N·m), if selected.
    pub fn coriolis(&self) -> Option<&[Series]> {
        self.coriolis.as_deref()
    }

    /// The elongated-body model with Λ, Ω and E, if any of them is selected.
    pub fn hydrodynamics(&self) -> Option<&Hydrodynamics> {
        self.hydrodynamics.as_ref()
    }

    /// The entries of `q`, if derived.
    fn data(&self, q: Quantity) -> Option<Data<'_>> {
        if !self.selection.contains(q) {
            return None;
        }
        let hydro = self.hydrodynamics.as_ref();
        match q {
            Quantity::LinearJacobian => self.linear_jacobians.as_deref().map(Data::PerLink),
            Quantity::AngularJacobian => self.angular_jacobians.as_deref().map(Data::Numbers),
            Quantity::Inertia => self.inertia.as_ref().map(Data::Matrix),
            Quantity::CoriolisCoefficients => self
                .coriolis_coefficients
                .as_deref()
                .map(Data::Coefficients),
            Quantity::Coriolis => self.coriolis.as_deref().map(Data::Vector),
            Quantity::AddedMass => hydro.map(|h| Data::Matrix(&h.lambda)),
            Quantity::Damping => hydro.map(|h| Data::Matrix(&h.omega)),
            Quantity::Stiffness => hydro.map(|h| Data::Matrix(&h.stiffness)),
        }
    }

    /// Every series the listing prints.
    fn series(&self) -> impl Iterator<Item = &Series> {
        Quantity::ALL
            .into_iter()
            .filter_map(|q| self.data(q))
            .flat_map(|data| -> Box<dyn Iterator<Item = &Series> + '_> {
                match data {
                    Data::PerLink(ms) => Box::new(ms.iter().flat_map(Matrix::iter)),
                    Data::Numbers(_) => Box::new(std::iter::empty()),
                    Data::Matrix(m) => Box::new(m.iter()),
                    Data::Coefficients(v) | Data::Vector(v) => Box::new(v.iter()),
                }
            })
    }
}

/// The entries of one quantity.
#[derive(Clone, Copy)]
enum Data<'d> {
    /// One matrix per link (J_L).
    PerLink(&'d [Matrix<Series>]),
    /// One row of exact numbers per link (J_A).
    Numbers(&'d [Vec<Rational>]),
    /// One matrix (H, Λ, Ω, E).
    Matrix(&'d Matrix<Series>),
    /// h_ijk at `(i·N + j)·N + k`.
    Coefficients(&'d [Series]),
    /// One vector (c).
    Vector(&'d [Series]),
}

/// One quantity of the listing, named as the listing names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// `J_L`: the centroid linear Jacobians J_L(i), m/rad.
    LinearJacobian,
    /// `J_A`: the angular Jacobians J_A(i), dimensionless.
    AngularJacobian,
    /// `H`: the inertia tensor H(q), kg·m².
    Inertia,
    /// `h`: the Coriolis/centrifugal coefficients h_ijk, kg·m².
    CoriolisCoefficients,
    /// `c`: the Coriolis/centrifugal torques c(q, q̇) = Σ h_ijk q̇_j q̇_k, N·m.
    Coriolis,
    /// `Lambda`: the added-mass matrix Λ, kg·m².
    AddedMass,
    /// `Omega`: the damping-like matrix Ω (terms in U), kg·m²/s.
    Damping,
    /// `E`: the stiffness-like matrix E (terms in U²), N·m/rad.
    Stiffness,
}

impl Quantity {
    /// Every quantity, in listing order.
    pub const ALL: [Quantity; 8] = [
        Quantity::LinearJacobian,
        Quantity::AngularJacobian,
        Quantity::Inertia,
        Quantity::CoriolisCoefficients,
        Quantity::Coriolis,
        Quantity::AddedMass,
        Quantity::Damping,
        Quantity::Stiffness,
    ];

    /// The name in text output and the JSON key: `J_L`, `J_A`, `H`, `h`, `c`, `Lambda`,
    /// `Omega`, `E` (case matters: `H` is the inertia tensor, `h` the coefficients).
    pub fn name(self) -> &'static str {
        match self {
            Quantity::LinearJacobian => "J_L",
            Quantity::AngularJacobian => "J_A",
            Quantity::Inertia => "H",
            Quantity::CoriolisCoefficients => "h",
            Quantity::Coriolis => "c",
            Quantity::AddedMass => "Lambda",
            Quantity::Damping => "Omega",
            Quantity::Stiffness => "E",
        }
    }

    /// The name in LaTeX output.
    fn latex_name(self) -> &'static str {
        match self {
            Quantity::LinearJacobian => r"J_{L}",
            Quantity::AngularJacobian => r"J_{A}",
            Quantity::AddedMass => r"\Lambda",
            Quantity::Damping => r"\Omega",
            q => q.name(),
        }
    }

    fn bit(self) -> u8 {
        1 << self as u8
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not one of [`Quantity::name`]'s.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("unknown quantity `{0}`; valid names are {names}", names = valid_names())]
pub struct UnknownQuantity(pub String);

fn valid_names() -> String {
    Quantity::ALL.map(Quantity::name).join(", ")
}

impl FromStr for Quantity {
    type Err = UnknownQuantity;

    /// The quantity named `s` (surrounding white space ignored, case significant).
    fn from_str(s: &str) -> Result<Quantity, UnknownQuantity> {
        let s = s.trim();
        Quantity::ALL
            .into_iter()
            .find(|q| q.name() == s)
            .ok_or_else(|| UnknownQuantity(s.to_string()))
    }
}

/// A set of quantities to list (the listing keeps its own order whatever the order here).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Selection(u8);

impl Selection {
    /// Every quantity.
    pub const ALL: Selection = Selection(u8::MAX);

    /// Whether `q` is selected.
    pub fn contains(self, q: Quantity) -> bool {
        self.0 & q.bit() != 0
    }
}

impl Default for Selection {
    fn default() -> Selection {
        Selection::ALL
    }
}

impl FromIterator<Quantity> for Selection {
    fn from_iter<I: IntoIterator<Item = Quantity>>(iter: I) -> Selection {
        Selection(iter.into_iter().fold(0, |m, q| m | q.bit()))
    }
}

impl FromStr for Selection {
    type Err = UnknownQuantity;

    /// A comma-separated list of names, e.g. `H,c`.
    ///
    /// ```
    /// use symbolic::mechanics::derivation::{Quantity, Selection};
    /// let s: Selection = "H,c".parse().unwrap();
    /// assert!(s.contains(Quantity::Inertia) && !s.contains(Quantity::CoriolisCoefficients));
    /// assert!("H,x".parse::<Selection>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Selection, UnknownQuantity> {
        s.split(',').map(str::parse).collect()
    }
}

/// A derivation ready to print: what to call it and, optionally, the numbers to fold
/// into the coefficients. It lists the quantities the derivation has.
#[derive(Clone, Copy, Debug)]
pub struct Listing<'a> {
    derivation: &'a Derivation,
    description: &'a str,
    values: Option<&'a HashMap<Symbol, f64>>,
}

/// An expression as printed: exact, or with numbers folded in.
enum Entry<'s> {
    Exact(&'s Series),
    Bound(Series<f64>),
}

impl Entry<'_> {
    fn is_zero(&self) -> bool {
        match self {
            Entry::Exact(s) => s.is_zero(),
            Entry::Bound(s) => s.is_zero(),
        }
    }
}

/// The printer of a listing and, with numbers bound, the folding of them.
struct Expressions<'v> {
    printer: Printer,
    folding: Option<Folding<'v>>,
}

impl Expressions<'_> {
    /// `s` as it is printed.
    fn entry<'s>(&mut self, s: &'s Series) -> Entry<'s> {
        match &mut self.folding {
            Some(f) => Entry::Bound(f.fold(&mut self.printer, s)),
            None => Entry::Exact(s),
        }
    }

    fn print(
        &mut self,
        out: &mut (impl fmt::Write + ?Sized),
        e: &Entry<'_>,
        syntax: Syntax,
    ) -> fmt::Result {
        match e {
            Entry::Exact(s) => self.printer.write(out, *s, syntax),
            Entry::Bound(s) => self.printer.write(out, s, syntax),
        }
    }

    /// Prints `s` (folded, with numbers bound).
    fn write(
        &mut self,
        out: &mut (impl fmt::Write + ?Sized),
        s: &Series,
        syntax: Syntax,
    ) -> fmt::Result {
        let e = self.entry(s);
        self.print(out, &e, syntax)
    }
}

/// Binding numbers to symbols canonically (see the module documentation): the digits of
/// the folded coefficients depend only on the series and the numbers.
struct Folding<'v> {
    values: &'v HashMap<Symbol, f64>,
    /// Per monomial: its bound factors' product and the monomial of the others.
    monomials: HashMap<Monomial, (f64, Monomial)>,
    /// Scratch: term indices in print order.
    order: Vec<usize>,
}

impl Folding<'_> {
    fn fold(&mut self, printer: &mut Printer, s: &Series) -> Series<f64> {
        let mut order = std::mem::take(&mut self.order);
        printer.content_order(s, &mut order);
        let mut terms: Vec<Term<f64>> = Vec::with_capacity(order.len());
        for &i in &order {
            let t = s.terms()[i];
            let (factor, mono) = self.monomial(t.mono);
            terms.push(Term {
                trig: t.trig,
                mono,
                coeff: t.coeff.to_f64() * factor,
            });
        }
        self.order = order;
        // A stable sort: the terms that fall together keep print order.
        terms.sort_by_key(|t| (t.trig, t.mono));
        terms.dedup_by(|later, kept| {
            let same = (later.trig, later.mono) == (kept.trig, kept.mono);
            if same {
                kept.coeff += later.coeff;
            }
            same
        });
        Series::from_terms(terms)
    }

    fn monomial(&mut self, m: Monomial) -> (f64, Monomial) {
        let values = self.values;
        *self.monomials.entry(m).or_insert_with(|| {
            let mut factors: Vec<(String, Symbol, u32)> = m
                .factors()
                .into_iter()
                .map(|(s, e)| (s.name(), s, e))
                .collect();
            factors.sort_unstable();
            let mut product = 1.0;
            let mut kept = Vec::new();
            for (_, s, e) in factors {
                match values.get(&s) {
                    Some(v) => product *= v.powi(e as i32),
                    None => kept.push((s, e)),
                }
            }
            (product, Monomial::from_factors(&kept))
        })
    }
}

impl<'a> Listing<'a> {
    /// The quantities of `derivation`, symbolic, under the heading `description`.
    pub fn new(derivation: &'a Derivation, description: &'a str) -> Listing<'a> {
        Listing {
            derivation,
            description,
            values: None,
        }
    }

    /// Folds the symbols that `values` names into the coefficients (SI values); the
    /// others stay symbolic. JSON then says `"parameters": "numeric"`.
    pub fn bind(self, values: &'a HashMap<Symbol, f64>) -> Listing<'a> {
        Listing {
            values: Some(values),
            ..self
        }
    }

    /// The printer and folding for this listing, every exact atom ranked (a bound
    /// listing folds in the exact series' print order).
    fn expressions(&self) -> Expressions<'a> {
        let mut printer = Printer::new();
        printer.rank(self.derivation.series());
        Expressions {
            printer,
            folding: self.values.map(|values| Folding {
                values,
                monomials: HashMap::new(),
                order: Vec::new(),
            }),
        }
    }

    /// Writes the plain-text listing (see the module documentation for the layout).
    ///
    /// ```
    /// use symbolic::mechanics::chain::Chain;
    /// use symbolic::mechanics::derivation::{Derivation, Listing};
    /// let d = Derivation::derive(&Chain::new(1).unwrap(), "H,c".parse().unwrap());
    /// let mut out = Vec::new();
    /// Listing::new(&d, "one link").write_text(&mut out).unwrap();
    /// assert_eq!(
    ///     String::from_utf8(out).unwrap(),
    ///     "# one link\nH[1,1] = Ic1 + Lc1^2*m1\nc[1] = 0\n"
    /// );
    /// ```
    ///
    /// # Errors
    /// Those of `out`.
    pub fn write_text<W: io::Write>(&self, out: W) -> io::Result<()> {
        self.write_lines(out, Syntax::Text)
    }

    /// Writes the LaTeX listing: one `align*` environment (see the module documentation).
    ///
    /// # Errors
    /// Those of `out`.
    pub fn write_latex<W: io::Write>(&self, out: W) -> io::Result<()> {
        self.write_lines(out, Syntax::Latex)
    }

    fn write_lines<W: io::Write>(&self, out: W, syntax: Syntax) -> io::Result<()> {
        let mut sink = IoSink { out, error: None };
        let result = self.lines(&mut sink, syntax);
        sink.finish(result)
    }

    fn lines(&self, out: &mut impl fmt::Write, syntax: Syntax) -> fmt::Result {
        let latex = syntax == Syntax::Latex;
        let mut x = self.expressions();
        let d = self.derivation;
        let n = d.links();
        writeln!(
            out,
            "{} {}",
            if latex { "%" } else { "#" },
            self.description
        )?;
        if latex {
            out.write_str("\\begin{align*}\n")?;
        }
        for q in Quantity::ALL {
            let Some(data) = d.data(q) else { continue };
            let name = if latex { q.latex_name() } else { q.name() };
            match data {
                Data::PerLink(matrices) => {
                    for (i, m) in matrices.iter().enumerate() {
                        let name = format!("{name}({})", i + 1);
                        self.matrix_lines(out, &mut x, &name, m, syntax)?;
                    }
                }
                Data::Numbers(rows) => {
                    let sep = if latex { ",\\ " } else { ", " };
                    for (i, row) in rows.iter().enumerate() {
                        write!(out, "{name}({}){}[", i + 1, equals(syntax))?;
                        for (j, r) in row.iter().enumerate() {
                            if j > 0 {
                                out.write_str(sep)?;
                            }
                            write!(out, "{r}")?;
                        }
                        out.write_char(']')?;
                        end_line(out, syntax)?;
                    }
                }
                Data::Matrix(m) => self.matrix_lines(out, &mut x, name, m, syntax)?,
                Data::Coefficients(h) => {
                    for (idx, e) in h.iter().enumerate().filter(|(_, e)| !e.is_zero()) {
                        indexed(out, name, &[idx / (n * n), idx / n % n, idx % n], syntax)?;
                        x.write(out, e, syntax)?;
                        end_line(out, syntax)?;
                    }
                }
                Data::Vector(v) => {
                    for (i, e) in v.iter().enumerate() {
                        indexed(out, name, &[i], syntax)?;
                        x.write(out, e, syntax)?;
                        end_line(out, syntax)?;
                    }
                }
            }
        }
        if latex {
            out.write_str("\\end{align*}\n")?;
        }
        Ok(())
    }

    /// The non-zero entries of `m`, one line each.
    fn matrix_lines(
        &self,
        out: &mut impl fmt::Write,
        x: &mut Expressions<'_>,
        name: &str,
        m: &Matrix<Series>,
        syntax: Syntax,
    ) -> fmt::Result {
        for i in 0..m.rows() {
            for (j, e) in m.row(i).iter().enumerate() {
                let e = x.entry(e);
                if e.is_zero() {
                    continue;
                }
                indexed(out, name, &[i, j], syntax)?;
                x.print(out, &e, syntax)?;
                end_line(out, syntax)?;
            }
        }
        Ok(())
    }
}

/// The assignment sign of a line.
fn equals(syntax: Syntax) -> &'static str {
    match syntax {
        Syntax::Text => " = ",
        Syntax::Latex => " &= ",
    }
}

/// `name[i,j] = ` in text, `name_{ij} &= ` in LaTeX, with 1-based indices.
fn indexed(out: &mut impl fmt::Write, name: &str, index: &[usize], syntax: Syntax) -> fmt::Result {
    out.write_str(name)?;
    out.write_str(if syntax == Syntax::Text { "[" } else { "_{" })?;
    for (n, i) in index.iter().enumerate() {
        if n > 0 && syntax == Syntax::Text {
            out.write_char(',')?;
        }
        write!(out, "{}", i + 1)?;
    }
    out.write_str(if syntax == Syntax::Text { "]" } else { "}" })?;
    out.write_str(equals(syntax))
}

fn end_line(out: &mut impl fmt::Write, syntax: Syntax) -> fmt::Result {
    out.write_str(match syntax {
        Syntax::Text => "\n",
        Syntax::Latex => " \\\\\n",
    })
}

/// A [`fmt::Write`] over an [`io::Write`] that keeps the I/O error a write hit.
struct IoSink<W> {
    out: W,
    error: Option<io::Error>,
}

impl<W: io::Write> fmt::Write for IoSink<W> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.out.write_all(s.as_bytes()).map_err(|e| {
            self.error = Some(e);
            fmt::Error
        })
    }
}

impl<W> IoSink<W> {
    /// The I/O outcome of a formatting `result`.
    fn finish(self, result: fmt::Result) -> io::Result<()> {
        match (result, self.error) {
            (Ok(()), _) => Ok(()),
            (Err(_), Some(e)) => Err(e),
            (Err(_), None) => Err(io::Error::other("a value could not be formatted")),
        }
    }
}

#[cfg(feature = "json")]
mod json {
    //! The JSON listing: `serde` views over the derivation, serialized by `serde_json`'s
    //! pretty printer. Each expression is printed into one reused buffer and serialized
    //! from there as a string (escaped as `serde_json` escapes every string).

    use super::{Data, Expressions, Listing, Quantity};
    use crate::matrix::Matrix;
    use crate::print::Syntax;
    use crate::rational::Rational;
    use crate::series::Series;
    use serde::ser::{Error as _, Serialize, SerializeMap, SerializeSeq, Serializer};
    use std::cell::RefCell;
    use std::io::{self, Write};

    /// The listing with the printer and the buffer every expression shares.
    struct Document<'l, 'a> {
        listing: &'l Listing<'a>,
        expressions: RefCell<Expressions<'a>>,
        buffer: RefCell<String>,
    }

    /// A view of part of the document in one syntax.
    #[derive(Clone, Copy)]
    struct View<'d, 'l, 'a, T> {
        doc: &'d Document<'l, 'a>,
        syntax: Syntax,
        part: T,
    }

    impl<'d, 'l, 'a, T> View<'d, 'l, 'a, T> {
        fn of<U>(&self, part: U) -> View<'d, 'l, 'a, U> {
            View {
                doc: self.doc,
                syntax: self.syntax,
                part,
            }
        }
    }

    /// Writes `items` as a JSON array of what `view` makes of each.
    fn seq<S: Serializer, T, V: Serialize>(
        s: S,
        items: impl ExactSizeIterator<Item = T>,
        view: impl Fn(T) -> V,
    ) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(items.len()))?;
        for item in items {
            seq.serialize_element(&view(item))?;
        }
        seq.end()
    }

    impl Serialize for Document<'_, '_> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let l = self.listing;
            let view = |syntax| View {
                doc: self,
                syntax,
                part: Quantities,
            };
            let mut map = s.serialize_map(Some(5))?;
            map.serialize_entry("description", l.description)?;
            map.serialize_entry("latex", &view(Syntax::Latex))?;
            map.serialize_entry("links", &l.derivation.links())?;
            let parameters = if l.values.is_some() {
                "numeric"
            } else {
                "symbolic"
            };
            map.serialize_entry("parameters", parameters)?;
            map.serialize_entry("text", &view(Syntax::Text))?;
            map.end()
        }
    }

    /// The JSON keys in byte order (the order `serde_json` gives a `Value`'s keys).
    const KEY_ORDER: [Quantity; 8] = [
        Quantity::Stiffness,
        Quantity::Inertia,
        Quantity::AngularJacobian,
        Quantity::LinearJacobian,
        Quantity::AddedMass,
        Quantity::Damping,
        Quantity::Coriolis,
        Quantity::CoriolisCoefficients,
    ];

    /// The object of every derived quantity.
    #[derive(Clone, Copy)]
    struct Quantities;

    impl Serialize for View<'_, '_, '_, Quantities> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let d = self.doc.listing.derivation;
            let mut map = s.serialize_map(None)?;
            for q in KEY_ORDER {
                if let Some(data) = d.data(q) {
                    map.serialize_entry(q.name(), &self.of(data))?;
                }
            }
            map.end()
        }
    }

    impl Serialize for View<'_, '_, '_, Data<'_>> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            match self.part {
                Data::PerLink(matrices) => seq(s, matrices.iter(), |m| self.of(m)),
                Data::Numbers(rows) => seq(s, rows.iter(), |row| self.of(Numbers(row.as_slice()))),
                Data::Matrix(m) => self.of(m).serialize(s),
                Data::Coefficients(h) => self.of(Coefficients(h)).serialize(s),
                Data::Vector(v) => self.of(v).serialize(s),
            }
        }
    }

    /// Rows of expressions.
    impl Serialize for View<'_, '_, '_, &Matrix<Series>> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let m = self.part;
            seq(s, 0..m.rows(), |i| self.of(m.row(i)))
        }
    }

    /// A list of expressions.
    impl Serialize for View<'_, '_, '_, &[Series]> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            seq(s, self.part.iter(), |e| self.of(e))
        }
    }

    /// One expression, as the string the printer writes.
    impl Serialize for View<'_, '_, '_, &Series> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let doc = self.doc;
            let mut buffer = doc.buffer.borrow_mut();
            buffer.clear();
            doc.expressions
                .borrow_mut()
                .write(&mut *buffer, self.part, self.syntax)
                .map_err(|_| S::Error::custom("an expression could not be formatted"))?;
            s.serialize_str(&buffer)
        }
    }

    /// A row of exact numbers, each as a string.
    #[derive(Clone, Copy)]
    struct Numbers<'r>(&'r [Rational]);

    impl Serialize for View<'_, '_, '_, Numbers<'_>> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            seq(s, self.part.0.iter(), Collected)
        }
    }

    /// Any `Display` value as a JSON string.
    struct Collected<'v, T>(&'v T);

    impl<T: std::fmt::Display> Serialize for Collected<'_, T> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            s.collect_str(self.0)
        }
    }

    /// The non-zero h_ijk as `{"i", "j", "k", "value"}` objects (1-based indices).
    #[derive(Clone, Copy)]
    struct Coefficients<'h>(&'h [Series]);

    impl Serialize for View<'_, '_, '_, Coefficients<'_>> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let h = self.part.0;
            let n = self.doc.listing.derivation.links();
            let nonzero = h.iter().filter(|e| !e.is_zero()).count();
            let mut seq = s.serialize_seq(Some(nonzero))?;
            for (idx, e) in h.iter().enumerate().filter(|(_, e)| !e.is_zero()) {
                let index = [idx / (n * n), idx / n % n, idx % n];
                seq.serialize_element(&self.of(Coefficient { index, value: e }))?;
            }
            seq.end()
        }
    }

    /// One h_ijk.
    #[derive(Clone, Copy)]
    struct Coefficient<'h> {
        index: [usize; 3],
        value: &'h Series,
    }

    impl Serialize for View<'_, '_, '_, Coefficient<'_>> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut map = s.serialize_map(Some(4))?;
            for (key, i) in ["i", "j", "k"].into_iter().zip(self.part.index) {
                map.serialize_entry(key, &(i + 1))?;
            }
            map.serialize_entry("value", &self.of(self.part.value))?;
            map.end()
        }
    }

    impl Listing<'_> {
        /// Writes the JSON listing, pretty-printed, with a final newline (see the module
        /// documentation for the keys).
        ///
        /// ```
        /// use symbolic::mechanics::chain::Chain;
        /// use symbolic::mechanics::derivation::{Derivation, Listing};
        /// let d = Derivation::derive(&Chain::new(2).unwrap(), "H".parse().unwrap());
        /// let mut out = Vec::new();
        /// Listing::new(&d, "two links").write_json(&mut out).unwrap();
        /// let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        /// assert_eq!(v["text"]["H"][1][1], "Ic2 + Lc2^2*m2");
        /// assert_eq!(v["latex"]["H"][1][1], "I_{c2} + L_{c2}^{2} m_{2}");
        /// assert!(v["text"].get("c").is_none());
        /// ```
        ///
        /// # Errors
        /// Those of `out`.
        pub fn write_json<W: Write>(&self, mut out: W) -> io::Result<()> {
            let doc = Document {
                listing: self,
                expressions: RefCell::new(self.expressions()),
                buffer: RefCell::new(String::new()),
            };
            let mut ser = serde_json::Serializer::pretty(&mut out);
            doc.serialize(&mut ser).map_err(io::Error::from)?;
            out.write_all(b"\n")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atom::{Harmonic, Trig};

    #[test]
    fn quantities_parse_by_name_and_unknown_names_list_the_valid_ones() {
        for q in Quantity::ALL {
            assert_eq!(q.name().parse::<Quantity>(), Ok(q));
            assert_eq!(format!(" {q} ").parse::<Quantity>(), Ok(q));
        }
        let e = "Lamda".parse::<Quantity>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown quantity `Lamda`; valid names are J_L, J_A, H, h, c, Lambda, Omega, E"
        );
        assert!("h".parse::<Quantity>() != "H".parse::<Quantity>());
        let s: Selection = "c,H,c".parse().unwrap();
        for q in Quantity::ALL {
            let named = matches!(q, Quantity::Inertia | Quantity::Coriolis);
            assert_eq!(s.contains(q), named, "{q}");
            assert!(Selection::ALL.contains(q));
        }
        assert!("".parse::<Selection>().is_err());
        assert!("H,".parse::<Selection>().is_err());
    }

    #[test]
    fn only_the_selected_quantities_are_derived() {
        let chain = Chain::new(2).unwrap();
        let d = Derivation::derive(&chain, "c,Omega".parse().unwrap());
        assert!(d.coriolis().is_some() && d.hydrodynamics().is_some());
        assert!(d.inertia().is_none() && d.coriolis_coefficients().is_none());
        assert!(d.linear_jacobians().is_none() && d.angular_jacobians().is_none());
        let full = Derivation::derive(&chain, Selection::ALL);
        assert_eq!(d.coriolis(), full.coriolis());
        let dynamics = lagrange::Dynamics::derive(&chain);
        assert_eq!(full.inertia(), Some(&dynamics.inertia));
        assert_eq!(full.coriolis(), Some(dynamics.coriolis.as_slice()));
        assert_eq!(
            full.coriolis_coefficients(),
            Some(dynamics.coriolis_coefficients.as_slice())
        );
        let mut out = Vec::new();
        Listing::new(&d, "x").write_text(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains("\nc[2] = ") && text.contains("\nOmega[2,2] = "));
        assert!(!text.contains("\nH[") && !text.contains("\nLambda["));
    }

    /// Folding sums in print order whatever order the symbols were created in: the
    /// values make the order of summation visible (1e16 − 1e16 + 1 is 1 only in that
    /// order), and two isomorphic series, one with its symbols created in reverse, fold to
    /// the same number.
    #[test]
    fn folded_numbers_do_not_depend_on_the_order_symbols_were_created() {
        assert_eq!((1.0 + -1e16) + 1e16, 0.0, "the values are order-sensitive");
        assert_eq!((1e16 + -1e16) + 1.0, 1.0);
        let forward = ["fold_fwd_a", "fold_fwd_b", "fold_fwd_c"].map(Symbol::new);
        let mut reverse = ["fold_rev_c", "fold_rev_b", "fold_rev_a"].map(Symbol::new);
        reverse.reverse();
        let cos = Series::<Rational>::cos(&[1]);
        for symbols in [forward, reverse] {
            // Built from the last name to the first, so handles run against name order.
            let mut s = Series::zero();
            for &x in symbols.iter().rev() {
                s += &cos.mul_monomial(Monomial::power(x, 1));
            }
            let values: HashMap<Symbol, f64> =
                symbols.into_iter().zip([1e16, -1e16, 1.0]).collect();
            let mut folding = Folding {
                values: &values,
                monomials: HashMap::new(),
                order: Vec::new(),
            };
            let folded = folding.fold(&mut Printer::new(), &s);
            assert_eq!(
                folded,
                Series::term(1.0, Monomial::ONE, Trig::Cos(Harmonic::joint(0)))
            );
        }
    }

    /// A writer that fails once `room` bytes have been written.
    struct Full {
        room: usize,
    }

    impl io::Write for Full {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if buf.len() > self.room {
                return Err(io::Error::new(io::ErrorKind::StorageFull, "full"));
            }
            self.room -= buf.len();
            Ok(buf.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn write_errors_come_back_as_they_were() {
        let d = Derivation::derive(&Chain::new(2).unwrap(), Selection::ALL);
        let l = Listing::new(&d, "two links");
        for room in [0, 10, 500] {
            let e = l.write_text(Full { room }).unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::StorageFull);
            let e = l.write_latex(Full { room }).unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::StorageFull);
            #[cfg(feature = "json")]
            {
                let e = l.write_json(Full { room }).unwrap_err();
                assert_eq!(e.kind(), io::ErrorKind::StorageFull);
            }
        }
    }

    /// The streamed JSON is exactly what `serde_json` pretty-prints for the value it
    /// parses to (keys sorted, as a `Value` orders them), and every text line carries the
    /// JSON's expression for the same entry.
    #[cfg(feature = "json")]
    #[test]
    fn json_is_serde_json_pretty_printing_of_its_value_and_agrees_with_the_text() {
        let values: HashMap<Symbol, f64> = Chain::new(3)
            .unwrap()
            .parameters()
            .into_iter()
            .zip(1..)
            .map(|(s, i)| (s, 0.25 * f64::from(i) - 1.0))
            .collect();
        for n in 1..=3 {
            let chain = Chain::new(n).unwrap();
            for selection in [
                Selection::ALL,
                "h".parse().unwrap(),
                "J_A,E".parse().unwrap(),
            ] {
                let d = Derivation::derive(&chain, selection);
                for listing in [
                    Listing::new(&d, "a \"quoted\" \\ title"),
                    Listing::new(&d, "numbers").bind(&values),
                ] {
                    let mut out = Vec::new();
                    listing.write_json(&mut out).unwrap();
                    let out = String::from_utf8(out).unwrap();
                    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
                    assert_eq!(out, serde_json::to_string_pretty(&v).unwrap() + "\n");
                    let mut text = Vec::new();
                    listing.write_text(&mut text).unwrap();
                    for line in String::from_utf8(text).unwrap().lines().skip(1) {
                        let (lhs, rhs) = line.split_once(" = ").unwrap();
                        let (name, index) = lhs.split_once('[').unwrap_or((lhs, ""));
                        let index: Vec<usize> = index
                            .trim_end_matches(']')
                            .split(',')
                            .filter_map(|i| i.parse::<usize>().ok())
                            .map(|i| i - 1)
                            .collect();
                        let t = &v["text"];
                        let expected = match (name, index.as_slice()) {
                            ("h", &[i, j, k]) => t["h"]
                                .as_array()
                                .unwrap()
                                .iter()
                                .find(|e| e["i"] == i + 1 && e["j"] == j + 1 && e["k"] == k + 1)
                                .map(|e| e["value"].clone())
                                .unwrap(),
                            (_, &[i]) => t[name][i].clone(),
                            (_, &[i, j]) => {
                                let (q, link) = name.split_once('(').unwrap_or((name, ""));
                                match link.trim_end_matches(')').parse::<usize>() {
                                    Ok(l) => t[q][l - 1][i][j].clone(),
                                    Err(_) => t[q][i][j].clone(),
                                }
                            }
                            _ => continue, // J_A(i) = [..]: rows of numbers
                        };
                        assert_eq!(expected, rhs, "{line}");
                    }
                }
            }
        }
    }
}
