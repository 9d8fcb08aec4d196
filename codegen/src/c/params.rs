//! Run-time parameters in C: each parameter struct of the Rust module (`Params`,
//! `FloatingParams`) as a C struct with the same fields, and its constructor `new` as an
//! init function computing the same parameter-only constants.
//!
//! The constructor's straight-line part (the validation call, the shared subexpressions
//! `pk…`, the tables `let mu: [[f64; N]; N] = …`) is translated statement by statement
//! like a function body, each table stored into the struct's field of that name. What
//! follows in `Params::new` (suffix sums back to relative angles, M = Λ + H(0), its
//! Cholesky factor and the state space A, B) is loops over those tables, written here once
//! in C in the Rust's order of operations ([`PARAMS_TAIL`]). A field the C leaves unset is
//! an error, never a struct with garbage in it.

use super::expr::{CExpr, Scope};
use super::function::{Aliases, declarator, shape_of};
use super::text::comment;
use super::{CInit, InitArgument};
use crate::EmitError;
use std::collections::{BTreeSet, HashMap};
use syn::{Expr, Pat, Stmt, Type};

fn error(ty: &str, problem: String) -> EmitError {
    EmitError::Derivation(format!("C emission of `{ty}::new`: {problem}"))
}

/// A parameter struct: its C name and fields (name, shape).
pub struct Struct {
    /// The Rust type (`Params`).
    pub rust: String,
    /// The C type (`chain3_params`).
    pub ty: String,
    /// Fields in declaration order.
    pub fields: Vec<(String, Vec<usize>)>,
    /// The Rust doc comment.
    pub doc: String,
}

/// `FloatingParams` → `floating_params`.
pub fn snake(rust: &str) -> String {
    let mut s = String::new();
    for (k, c) in rust.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if k > 0 {
                s.push('_');
            }
            s.push(c.to_ascii_lowercase());
        } else {
            s.push(c);
        }
    }
    s
}

/// The C struct of the Rust struct `item` (fields of `f64` arrays only).
pub fn structure(
    item: &syn::ItemStruct,
    prefix: &str,
    doc: String,
    aliases: &Aliases,
) -> Result<Struct, EmitError> {
    let rust = item.ident.to_string();
    let mut fields = Vec::new();
    for f in &item.fields {
        let name = f
            .ident
            .as_ref()
            .ok_or_else(|| error(&rust, "a tuple struct".into()))?
            .to_string();
        let shape = shape_of(&f.ty, aliases)
            .ok_or_else(|| error(&rust, format!("field `{name}` is not an f64 array")))?;
        fields.push((name, shape));
    }
    Ok(Struct {
        ty: format!("{prefix}_{}", snake(&rust)),
        rust,
        fields,
        doc,
    })
}

/// The typedef of `s` for the header.
pub fn typedef(s: &Struct, init: &str) -> String {
    let mut out = comment(
        &format!(
            "{}\n\nFilled by `{init}`, read by the functions below; its fields are the Rust \
             struct's (SI) and not meant to be set by hand.",
            s.doc
        ),
        "",
    );
    out.push_str(&format!("typedef struct {} {{\n", s.ty));
    for (name, shape) in &s.fields {
        out.push_str(&format!("    {};\n", declarator(name, shape, false)));
    }
    out.push_str(&format!("}} {};\n", s.ty));
    out
}

/// What the init function translates to.
pub struct Init {
    /// Its description for the harness and the docs.
    pub init: CInit,
    /// The prototype without `;`.
    pub prototype: String,
    /// The definition.
    pub definition: String,
    /// The static helpers it calls (`validate_links`, `validate_forebody`,
    /// `rows_summed`, `columns_summed`).
    pub helpers: BTreeSet<String>,
}

/// The C argument of a constructor argument: links, moments, speed or forebody.
fn argument(
    name: &str,
    ty: &Type,
    n: usize,
    rust: &str,
) -> Result<(InitArgument, String), EmitError> {
    let elem = |t: &Type| -> Option<(String, Option<usize>)> {
        let t = match t {
            Type::Reference(r) => &*r.elem,
            t => t,
        };
        match t {
            Type::Array(a) => {
                let len = match &a.len {
                    Expr::Lit(syn::ExprLit {
                        lit: syn::Lit::Int(i),
                        ..
                    }) => i.base10_parse().ok()?,
                    _ => return None,
                };
                match &*a.elem {
                    Type::Path(p) => Some((p.path.segments.last()?.ident.to_string(), Some(len))),
                    _ => None,
                }
            }
            Type::Path(p) => Some((p.path.segments.last()?.ident.to_string(), None)),
            _ => None,
        }
    };
    let bad = || {
        error(
            rust,
            format!("argument `{name}` of a type the C emitter does not know"),
        )
    };
    let (ty, len) = elem(ty).ok_or_else(bad)?;
    Ok(match (ty.as_str(), len) {
        ("Link", Some(l)) if l == n => (
            InitArgument::Links,
            format!("const fishdyn_link {name}[{n}]"),
        ),
        ("Moments", Some(l)) if l == n => (
            InitArgument::Moments,
            format!("const fishdyn_moments {name}[{n}]"),
        ),
        ("f64", None) => (InitArgument::Speed, format!("double {name}")),
        ("Forebody", None) => (
            InitArgument::Forebody,
            format!("const fishdyn_forebody *{name}"),
        ),
        _ => return Err(bad()),
    })
}

/// Translates `impl Rust { fn new(…) }`'s constructor into `<ty>_init`.
///
/// # Errors
///
/// [`EmitError::Derivation`] for a statement outside what is described in the module
/// docs, or a field of the struct the C would leave unset.
pub fn init(s: &Struct, new: &syn::ImplItemFn, doc: &str, n: usize) -> Result<Init, EmitError> {
    let fail = |p: String| error(&s.rust, p);
    let name = format!("{}_init", s.ty);
    let mut arguments = Vec::new();
    let mut c_args = vec![format!("{} *params", s.ty)];
    let mut pointers = Vec::new();
    let mut scope_names: HashMap<String, String> = HashMap::new();
    for arg in &new.sig.inputs {
        let syn::FnArg::Typed(t) = arg else {
            return Err(fail("a constructor taking `self`".into()));
        };
        let Pat::Ident(i) = &*t.pat else {
            return Err(fail("an argument that is not a plain name".into()));
        };
        let arg_name = i.ident.to_string();
        let (kind, decl) = argument(&arg_name, &t.ty, n, &s.rust)?;
        if kind == InitArgument::Forebody {
            pointers.push(arg_name.clone());
        }
        scope_names.insert(arg_name.clone(), arg_name.clone());
        arguments.push(kind);
        c_args.push(decl);
    }
    c_args.push("fishdyn_params_error *error".into());
    let prototype = format!("fishdyn_status {name}({})", c_args.join(", "));
    let mut body = String::new();
    let mut helpers = BTreeSet::new();
    let mut assigned: BTreeSet<String> = BTreeSet::new();
    let field_shape: HashMap<&str, &Vec<usize>> =
        s.fields.iter().map(|(f, sh)| (f.as_str(), sh)).collect();
    let mut tail = false;
    for stmt in &new.block.stmts {
        let scope = Scope {
            names: &scope_names,
            receiver: None,
            pointers: &pointers,
        };
        match stmt {
            // `validate(links, moments, speed)?;`, `validate_forebody(forebody)?;` and
            // `validate_on_line(links)?;`
            Stmt::Expr(Expr::Try(t), Some(_)) => {
                if let Some(text) = validation_call(t, &scope, &mut helpers, &fail)? {
                    body.push_str(&format!(
                        "    {{\n        const fishdyn_status status = {text};\n        if (status != FISHDYN_OK) {{\n            return status;\n        }}\n    }}\n"
                    ));
                }
            }
            Stmt::Local(local) if !tail => {
                let Some(init) = &local.init else {
                    return Err(fail("a `let` without a value".into()));
                };
                let (ident, typed) = match &local.pat {
                    Pat::Ident(i) => (i.ident.to_string(), false),
                    Pat::Type(t) => match &*t.pat {
                        Pat::Ident(i) => (i.ident.to_string(), true),
                        _ => return Err(fail("a typed pattern that is not a name".into())),
                    },
                    _ => return Err(fail("a `let` pattern the C emitter does not know".into())),
                };
                if matches!(&*init.expr, Expr::Closure(_)) {
                    // The loops over the tables begin: the template below.
                    tail = true;
                    continue;
                }
                if typed {
                    let Some(shape) = field_shape.get(ident.as_str()) else {
                        return Err(fail(format!(
                            "the table `{ident}` is no field of the struct"
                        )));
                    };
                    let mut entries = Vec::new();
                    flatten(&init.expr, shape, &mut Vec::new(), &mut entries)
                        .map_err(|p| fail(format!("table `{ident}`: {p}")))?;
                    for (index, e) in entries {
                        let v = CExpr::from_rust(e, &scope)?;
                        let idx: String = index.iter().map(|i| format!("[{i}]")).collect();
                        body.push_str(&format!("    params->{ident}{idx} = {};\n", v.render()));
                    }
                    assigned.insert(ident.clone());
                    // Later statements read the table from the struct.
                    scope_names.insert(ident.clone(), format!("params->{ident}"));
                } else {
                    let v = CExpr::from_rust(&init.expr, &scope)?;
                    if super::names::is_reserved(&ident) {
                        return Err(fail(format!("a constant named `{ident}`")));
                    }
                    body.push_str(&format!("    const double {ident} = {};\n", v.render()));
                    scope_names.insert(ident.clone(), ident);
                }
            }
            Stmt::Local(_) | Stmt::Expr(..) if tail => {}
            // `Ok(FloatingParams { general })`: every field set above.
            Stmt::Expr(Expr::Call(_), None) => {}
            _ => return Err(fail("a statement the C emitter does not know".into())),
        }
    }
    if tail {
        if s.rust != "Params" {
            return Err(fail("loops over the tables outside `Params::new`".into()));
        }
        for needed in [
            "mu",
            "diagonal",
            "lambda_theta",
            "omega_theta",
            "stiffness_theta",
        ] {
            if !assigned.contains(needed) {
                return Err(fail(format!(
                    "the table `{needed}` is not computed before the loops"
                )));
            }
        }
        body.push_str(&PARAMS_TAIL.replace("N_LINKS", &n.to_string()));
        helpers.insert("newton_sqrt".to_string());
        helpers.insert("rows_summed".to_string());
        helpers.insert("columns_summed".to_string());
        assigned
            .extend(["lambda", "omega", "stiffness", "mass_linear", "a", "b"].map(String::from));
    }
    if let Some((f, _)) = s.fields.iter().find(|(f, _)| !assigned.contains(f)) {
        return Err(fail(format!("the field `{f}` would be left unset in C")));
    }
    let mut definition = comment(&init_doc(doc), "");
    definition.push_str(&prototype);
    definition.push_str("\n{\n");
    definition.push_str(&body);
    definition.push_str("    if (error != NULL) {\n        error->status = FISHDYN_OK;\n    }\n    return FISHDYN_OK;\n}\n");
    Ok(Init {
        init: CInit {
            rust_type: s.rust.clone(),
            ty: s.ty.clone(),
            name,
            arguments,
        },
        prototype,
        definition,
        helpers,
    })
}

/// The C call of the validation `t` (`validate(links, moments, speed)?` or
/// `validate_forebody(forebody)?`), the helpers it needs added to `helpers`; `None` for
/// `validate_on_line(links)?`, which has nothing to check in C: `fishdyn_link` has no
/// lateral centroid, so every C link lies on its line.
fn validation_call(
    t: &syn::ExprTry,
    scope: &Scope<'_>,
    helpers: &mut BTreeSet<String>,
    fail: &dyn Fn(String) -> EmitError,
) -> Result<Option<String>, EmitError> {
    let Expr::Call(call) = &*t.expr else {
        return Err(fail("a `?` on other than a validation call".into()));
    };
    let Expr::Path(p) = &*call.func else {
        return Err(fail("a call of other than a path".into()));
    };
    let f = p
        .path
        .segments
        .last()
        .map(|s| s.ident.to_string())
        .unwrap_or_default();
    let args: Vec<&Expr> = call.args.iter().collect();
    Ok(Some(match (f.as_str(), args.as_slice()) {
        ("validate_on_line", [_]) => return Ok(None),
        ("validate", [links, moments, speed]) => {
            let links = CExpr::from_rust(links, scope)?.render();
            // The defaults `&[Moments::default(); N]` (all zero) are valid:
            // nothing to check, NULL.
            let moments = match moments {
                Expr::Reference(r) if matches!(&*r.expr, Expr::Repeat(_)) => "NULL".to_string(),
                m => CExpr::from_rust(m, scope)?.render(),
            };
            let speed = CExpr::from_rust(speed, scope)?.render();
            helpers.insert("invalid".to_string());
            helpers.insert("validate_links".to_string());
            format!("validate_links({links}, {moments}, {speed}, error)")
        }
        ("validate_forebody", [forebody]) => {
            let forebody = CExpr::from_rust(forebody, scope)?.render();
            helpers.insert("invalid".to_string());
            helpers.insert("validate_forebody".to_string());
            format!("validate_forebody({forebody}, error)")
        }
        _ => return Err(fail(format!("the call `{f}` with `?`"))),
    }))
}

/// The init function's comment: the Rust constructor's doc, then the C conventions.
pub fn init_doc(doc: &str) -> String {
    let doc = doc.split("# Errors").next().unwrap_or(doc).trim();
    format!(
        "{doc}\n\nReturns FISHDYN_OK, or the first problem found (the Rust constructor's error, in \
         the same order of checks), which `error` (may be NULL) then details: the 0-based link \
         (-1 for none), the field and its value."
    )
}

/// The entries of the nested array literal `e` of shape `shape`, with their indices.
fn flatten<'e>(
    e: &'e Expr,
    shape: &[usize],
    index: &mut Vec<usize>,
    out: &mut Vec<(Vec<usize>, &'e Expr)>,
) -> Result<(), String> {
    match shape.split_first() {
        None => {
            out.push((index.clone(), e));
            Ok(())
        }
        Some((&n, rest)) => match e {
            Expr::Array(a) if a.elems.len() == n => {
                for (i, el) in a.elems.iter().enumerate() {
                    index.push(i);
                    flatten(el, rest, index, out)?;
                    index.pop();
                }
                Ok(())
            }
            _ => Err(format!("not an array literal of {n} entries")),
        },
    }
}

/// The rest of `Params::new` in C, after the tables μ, diag, Λ^θ, Ω^θ, E^θ are stored
/// (`N_LINKS` stands for N): the same loops in the same order as the Rust, so every value
/// is the Rust's bit for bit (no operation here is fused, in either language).
const PARAMS_TAIL: &str = "    {
        /* Back to relative angles (theta = T q, T lower triangular of ones):
           (T^T X)_ij = sum over l >= i of X_lj and (X T)_ij = sum over k >= j of X_ik,
           as suffix sums. M = Lambda + H(0) = T^T (Lambda^theta + M^theta(0)) T. */
        double chol[N_LINKS][N_LINKS];
        int i, j, k, r;
        for (i = 0; i < N_LINKS; ++i) {
            for (j = 0; j < N_LINKS; ++j) {
                params->lambda[i][j] = params->lambda_theta[i][j];
                params->omega[i][j] = params->omega_theta[i][j];
                params->stiffness[i][j] = params->stiffness_theta[i][j];
                params->mass_linear[i][j] = params->lambda_theta[i][j]
                    + (i == j ? params->diagonal[i] : params->mu[i][j]);
                chol[i][j] = 0.0;
            }
        }
        rows_summed(params->lambda);
        columns_summed(params->lambda);
        rows_summed(params->omega);
        rows_summed(params->stiffness);
        rows_summed(params->mass_linear);
        columns_summed(params->mass_linear);
        /* Cholesky factor of M, then A = [[0, I], [-M^-1 E, -M^-1 Omega]], B = [0; M^-1]. */
        for (j = 0; j < N_LINKS; ++j) {
            double d = params->mass_linear[j][j];
            for (k = 0; k < j; ++k) {
                d -= chol[j][k] * chol[j][k];
            }
            if (!(d > 0.0) || !isfinite(d)) {
                if (error != NULL) {
                    error->status = FISHDYN_MASS_NOT_POSITIVE_DEFINITE;
                    error->link = -1;
                    error->field = \"mass_linear\";
                    error->value = d;
                }
                return FISHDYN_MASS_NOT_POSITIVE_DEFINITE;
            }
            d = newton_sqrt(d);
            chol[j][j] = d;
            for (i = j + 1; i < N_LINKS; ++i) {
                double s = params->mass_linear[i][j];
                for (k = 0; k < j; ++k) {
                    s -= chol[i][k] * chol[j][k];
                }
                chol[i][j] = s / d;
            }
        }
        for (i = 0; i < 2 * N_LINKS; ++i) {
            for (j = 0; j < 2 * N_LINKS; ++j) {
                params->a[i][j] = 0.0;
            }
            for (j = 0; j < N_LINKS; ++j) {
                params->b[i][j] = 0.0;
            }
        }
        for (j = 0; j < N_LINKS; ++j) {
            /* M^-1 times the unit vector j, column j of E and column j of Omega. */
            double y[3][N_LINKS];
            params->a[j][N_LINKS + j] = 1.0;
            for (i = 0; i < N_LINKS; ++i) {
                y[0][i] = 0.0;
                y[1][i] = params->stiffness[i][j];
                y[2][i] = params->omega[i][j];
            }
            y[0][j] = 1.0;
            for (r = 0; r < 3; ++r) {
                for (i = 0; i < N_LINKS; ++i) {
                    for (k = 0; k < i; ++k) {
                        y[r][i] -= chol[i][k] * y[r][k];
                    }
                    y[r][i] /= chol[i][i];
                }
                for (i = N_LINKS - 1; i >= 0; --i) {
                    for (k = i + 1; k < N_LINKS; ++k) {
                        y[r][i] -= chol[k][i] * y[r][k];
                    }
                    y[r][i] /= chol[i][i];
                }
            }
            for (i = 0; i < N_LINKS; ++i) {
                params->b[N_LINKS + i][j] = y[0][i];
                params->a[N_LINKS + i][j] = -y[1][i];
                params->a[N_LINKS + i][N_LINKS + j] = -y[2][i];
            }
        }
    }
";

/// The static helpers of the init functions in the order they are defined (each only
/// calls those before it).
pub const HELPERS: [&str; 6] = [
    "invalid",
    "validate_links",
    "validate_forebody",
    "newton_sqrt",
    "rows_summed",
    "columns_summed",
];

/// The static helper `name` of the init functions, for a chain of `n` links.
pub fn helper(name: &str, n: usize) -> Option<String> {
    let text = match name {
        "invalid" => {
            "/* Returns status, described in error (when not NULL). */
static fishdyn_status invalid(fishdyn_params_error *error, fishdyn_status status, int link,
                              const char *field, double value)
{
    if (error != NULL) {
        error->status = status;
        error->link = link;
        error->field = field;
        error->value = value;
    }
    return status;
}
"
        }
        "validate_links" => {
            "/* The Rust `validate`: every link's mass, inertia and length finite and > 0, its centroid
   finite in [0, length], every added-mass moment finite and >= 0 (none with moments NULL),
   the speed finite and >= 0; the first violation is returned and described in error. */
static fishdyn_status validate_links(const fishdyn_link links[N_LINKS],
                                     const fishdyn_moments moments[N_LINKS], double speed,
                                     fishdyn_params_error *error)
{
    int i;
    for (i = 0; i < N_LINKS; ++i) {
        const fishdyn_link *l = &links[i];
        if (!isfinite(l->mass) || !(l->mass > 0.0)) {
            return invalid(error, FISHDYN_INVALID_LINK, i, \"mass\", l->mass);
        }
        if (!isfinite(l->inertia) || !(l->inertia > 0.0)) {
            return invalid(error, FISHDYN_INVALID_LINK, i, \"inertia\", l->inertia);
        }
        if (!isfinite(l->length) || !(l->length > 0.0)) {
            return invalid(error, FISHDYN_INVALID_LINK, i, \"length\", l->length);
        }
        if (!isfinite(l->centroid) || !(l->centroid >= 0.0 && l->centroid <= l->length)) {
            return invalid(error, FISHDYN_INVALID_LINK, i, \"centroid\", l->centroid);
        }
        if (moments != NULL) {
            const fishdyn_moments *m = &moments[i];
            const double values[5] = {m->m0, m->m1, m->m2, m->start, m->end};
            static const char *const fields[5] = {\"m0\", \"m1\", \"m2\", \"start\", \"end\"};
            int f;
            for (f = 0; f < 5; ++f) {
                if (!isfinite(values[f]) || values[f] < 0.0) {
                    return invalid(error, FISHDYN_INVALID_MOMENT, i, fields[f], values[f]);
                }
            }
        }
    }
    if (!isfinite(speed) || speed < 0.0) {
        return invalid(error, FISHDYN_INVALID_SPEED, -1, \"speed\", speed);
    }
    return FISHDYN_OK;
}
"
        }
        "validate_forebody" => {
            "/* The Rust `validate_forebody`: mass and inertia finite and > 0, the centroid finite and >= 0. */
static fishdyn_status validate_forebody(const fishdyn_forebody *forebody,
                                        fishdyn_params_error *error)
{
    if (!isfinite(forebody->mass) || !(forebody->mass > 0.0)) {
        return invalid(error, FISHDYN_INVALID_FOREBODY, -1, \"mass\", forebody->mass);
    }
    if (!isfinite(forebody->inertia) || !(forebody->inertia > 0.0)) {
        return invalid(error, FISHDYN_INVALID_FOREBODY, -1, \"inertia\", forebody->inertia);
    }
    if (!isfinite(forebody->centroid) || !(forebody->centroid >= 0.0)) {
        return invalid(error, FISHDYN_INVALID_FOREBODY, -1, \"centroid\", forebody->centroid);
    }
    return FISHDYN_OK;
}
"
        }
        "newton_sqrt" => {
            "/* The Rust constructor's square root, bit for bit: Newton's iteration from the
   bit-level guess (exponent halved), eight steps. */
static double newton_sqrt(double x)
{
    union {
        double d;
        uint64_t u;
    } guess;
    double r;
    int i;
    guess.d = x;
    guess.u = (guess.u >> 1) + ((uint64_t)1023 << 51);
    r = guess.d;
    for (i = 0; i < 8; ++i) {
        r = 0.5 * (r + x / r);
    }
    return r;
}
"
        }
        "rows_summed" => {
            "/* x[i][j] += x[i + 1][j] from the second-to-last row up: x becomes T^T x. */
static void rows_summed(double x[N_LINKS][N_LINKS])
{
    int i, j;
    for (i = N_LINKS - 2; i >= 0; --i) {
        for (j = 0; j < N_LINKS; ++j) {
            x[i][j] += x[i + 1][j];
        }
    }
}
"
        }
        "columns_summed" => {
            "/* x[i][j] += x[i][j + 1] from the second-to-last column leftwards: x becomes x T. */
static void columns_summed(double x[N_LINKS][N_LINKS])
{
    int i, j;
    for (i = 0; i < N_LINKS; ++i) {
        for (j = N_LINKS - 2; j >= 0; --j) {
            x[i][j] += x[i][j + 1];
        }
    }
}
"
        }
        _ => return None,
    };
    Some(text.replace("N_LINKS", &n.to_string()))
}
