//! One emitted Rust function as a C function: the arguments from its signature (arrays
//! in, arrays out: the returned array or tuple of arrays becomes output arguments), its
//! `let` statements as `const double` locals, its `sin_cos` call as one `sin_cos(x, &s,
//! &c)` per angle, its result as stores into the outputs.

use super::expr::{CExpr, Scope};
use super::names;
use super::text::comment;
use super::{CArgument, CFunction};
use crate::{EmitError, OpCount};
use std::collections::{BTreeSet, HashMap};
use syn::{Expr, Pat, Stmt, Type};

/// Shapes of the module's type aliases (`Matrix` = `[4, 4]`, …).
pub type Aliases = HashMap<String, Vec<usize>>;

fn error(function: &str, problem: String) -> EmitError {
    EmitError::Derivation(format!("C emission of `{function}`: {problem}"))
}

fn array_len(e: &Expr) -> Option<usize> {
    match e {
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(i),
            ..
        }) => i.base10_parse().ok(),
        _ => None,
    }
}

/// The shape of a value of type `ty`: `[]` for `f64`, `[n]` for `[f64; n]`, `[r, c]` for
/// `[[f64; c]; r]` (outer first), through references and the module's aliases.
pub fn shape_of(ty: &Type, aliases: &Aliases) -> Option<Vec<usize>> {
    match ty {
        Type::Reference(r) => shape_of(&r.elem, aliases),
        Type::Paren(p) => shape_of(&p.elem, aliases),
        Type::Array(a) => {
            let mut inner = shape_of(&a.elem, aliases)?;
            inner.insert(0, array_len(&a.len)?);
            Some(inner)
        }
        Type::Path(p) => {
            let ident = p.path.get_ident()?.to_string();
            if ident == "f64" {
                Some(Vec::new())
            } else {
                aliases.get(&ident).cloned()
            }
        }
        _ => None,
    }
}

/// `const double q[4]`, `double H[4][4]`, `double u`.
pub fn declarator(name: &str, shape: &[usize], constant: bool) -> String {
    let mut s = String::new();
    if constant && !shape.is_empty() {
        s.push_str("const ");
    }
    s.push_str("double ");
    s.push_str(name);
    for d in shape {
        s.push_str(&format!("[{d}]"));
    }
    s
}

/// A translated function: what the header declares and the source defines.
pub struct Translated {
    /// Name, arguments, operation count.
    pub function: CFunction,
    /// The prototype without its `;`.
    pub prototype: String,
    /// The definition.
    pub definition: String,
    /// The helpers the body calls (`mul_add`, `sin_cos`, …).
    pub helpers: BTreeSet<String>,
}

/// What the function is a method of, in run-time mode.
pub struct Receiver<'a> {
    /// The C struct type (`chain3_params`).
    pub ty: &'a str,
    /// The argument's name (`params`).
    pub name: &'a str,
}

/// One statement of the body.
enum Line {
    Local(String, CExpr),
    SinCos {
        angle: CExpr,
        sin: String,
        cos: String,
    },
    Store(String, CExpr),
}

/// Translates the Rust function `rust_name(sig) { block }` into the C function
/// `c_name`, with `doc` as its comment and `receiver` for a method of a parameter struct.
///
/// # Errors
///
/// [`EmitError::Derivation`] naming the function for anything outside the emitted
/// straight-line subset.
pub fn translate(
    c_name: &str,
    sig: &syn::Signature,
    block: &syn::Block,
    doc: &str,
    receiver: Option<&Receiver<'_>>,
    aliases: &Aliases,
) -> Result<Translated, EmitError> {
    let rust_name = sig.ident.to_string();
    let fail = |p: String| error(&rust_name, p);
    let (inputs, outputs) = arguments(sig, aliases, receiver, &fail)?;
    // Names in scope: the arguments, then each local (renamed where C reserves it).
    let mut scope_names: HashMap<String, String> = HashMap::new();
    let mut taken: BTreeSet<String> = BTreeSet::new();
    for a in inputs.iter().chain(&outputs) {
        taken.insert(a.name.clone());
    }
    for a in &inputs {
        scope_names.insert(a.name.clone(), a.name.clone());
        // The Rust name of an unread argument is `_name`.
        scope_names.insert(format!("_{}", a.name), a.name.clone());
    }
    if let Some(r) = receiver {
        taken.insert(r.name.to_string());
    }
    let mut lines = Vec::new();
    let mut count = OpCount::default();
    let stmts = &block.stmts;
    let (body, tail) = match stmts.split_last() {
        Some((Stmt::Expr(e, None), body)) => (body, e),
        _ => return Err(fail("the body does not end in its result".into())),
    };
    let pointers: Vec<String> = Vec::new();
    let mut unused = 0usize;
    for stmt in body {
        let local = match stmt {
            Stmt::Local(l) => l,
            _ => return Err(fail("a statement that is not a `let`".into())),
        };
        let init = &local
            .init
            .as_ref()
            .ok_or_else(|| fail("a `let` without a value".into()))?
            .expr;
        let scope = Scope {
            names: &scope_names,
            receiver: receiver.map(|r| r.name),
            pointers: &pointers,
        };
        match &local.pat {
            Pat::Ident(i) => {
                let value = CExpr::from_rust(init, &scope)?;
                value.count(&mut count);
                let rust = i.ident.to_string();
                let c = fresh(&rust, &mut taken);
                scope_names.insert(rust, c.clone());
                lines.push(Line::Local(c, value));
            }
            Pat::Slice(pairs) => {
                let mut bound = Vec::new();
                for (angle, names_of_pair) in sin_cos_pattern(init, pairs, &scope, &fail)? {
                    angle.count(&mut count);
                    let mut cnames = Vec::new();
                    for (k, n) in names_of_pair.into_iter().enumerate() {
                        let rust = n.unwrap_or_else(|| {
                            unused += 1;
                            format!("{}_unused{unused}", ["sin", "cos"][k])
                        });
                        let c = fresh(&rust, &mut taken);
                        scope_names.insert(rust, c.clone());
                        cnames.push(c);
                    }
                    count.trig += 2;
                    bound.push((angle, cnames));
                }
                for (angle, mut cnames) in bound {
                    let cos = cnames.pop().expect("a pair");
                    let sin = cnames.pop().expect("a pair");
                    lines.push(Line::SinCos { angle, sin, cos });
                }
            }
            _ => return Err(fail("a `let` pattern the C emitter does not know".into())),
        }
    }
    let scope = Scope {
        names: &scope_names,
        receiver: receiver.map(|r| r.name),
        pointers: &pointers,
    };
    let input_names: Vec<String> = inputs.iter().map(|a| a.name.clone()).collect();
    let stores = Stores {
        outputs: &outputs,
        scope: &scope,
        inputs: &input_names,
        fail: &fail,
    };
    stores.push(tail, &mut count, &mut taken, &mut lines)?;
    // Arguments the body never reads are cast to void (-Wunused-parameter).
    let mut unread = Vec::new();
    let all: Vec<&CExpr> = lines
        .iter()
        .map(|l| match l {
            Line::Local(_, v) | Line::Store(_, v) => v,
            Line::SinCos { angle, .. } => angle,
        })
        .collect();
    let mut helpers = BTreeSet::new();
    for v in &all {
        v.calls(&mut helpers);
    }
    if lines.iter().any(|l| matches!(l, Line::SinCos { .. })) {
        // The C `sin_cos` is the Rust kernels' polynomials, written with `mul_add`.
        helpers.insert("sin_cos".to_string());
        helpers.insert("mul_add".to_string());
    }
    let mut arg_names: Vec<String> = receiver.iter().map(|r| r.name.to_string()).collect();
    arg_names.extend(input_names.iter().cloned());
    for a in &arg_names {
        let one = [a.clone()];
        if !all.iter().any(|v| v.reads_any(&one)) {
            unread.push(a.clone());
        }
    }
    let (prototype, def) = text(c_name, doc, receiver, &inputs, &outputs, &unread, &lines);
    Ok(Translated {
        function: CFunction {
            name: c_name.to_string(),
            rust_name,
            method_of: receiver.map(|r| r.ty.to_string()),
            inputs,
            outputs,
            ops: count,
        },
        prototype,
        definition: def,
        helpers,
    })
}

/// The stores of a function's result into its outputs.
struct Stores<'a> {
    /// The outputs, in order.
    outputs: &'a [CArgument],
    /// The names in scope after the body.
    scope: &'a Scope<'a>,
    /// The C names of the inputs.
    inputs: &'a [String],
    /// The error of the function being translated.
    fail: &'a dyn Fn(String) -> EmitError,
}

impl Stores<'_> {
    /// Appends to `lines` the stores of the result `tail`, one per output entry, after a
    /// local for each stored value that still reads an input.
    fn push(
        &self,
        tail: &Expr,
        count: &mut OpCount,
        taken: &mut BTreeSet<String>,
        lines: &mut Vec<Line>,
    ) -> Result<(), EmitError> {
        // The result: one array expression per output, shaped like the output.
        let results: Vec<&Expr> = match (tail, self.outputs.len()) {
            (Expr::Tuple(t), n) if n > 1 && t.elems.len() == n => t.elems.iter().collect(),
            (e, 1) => vec![e],
            _ => {
                return Err((self.fail)(
                    "a result that does not match the returned type".into(),
                ));
            }
        };
        let mut stores = Vec::new();
        for (value, out) in results.iter().zip(self.outputs) {
            let mut entries = Vec::new();
            flatten(value, &out.shape, &mut Vec::new(), &mut entries)
                .map_err(|p| (self.fail)(format!("output `{}`: {p}", out.name)))?;
            for (index, e) in entries {
                let v = CExpr::from_rust(e, self.scope)?;
                v.count(count);
                let target = format!(
                    "{}{}",
                    out.name,
                    index.iter().map(|i| format!("[{i}]")).collect::<String>()
                );
                stores.push((target, index, v));
            }
        }
        // Every input is read before the first store, so an output may share its memory with
        // an input: a stored value that still reads an input is computed into a local first.
        for (target, index, v) in &mut stores {
            if v.reads_any(self.inputs) {
                let out = target.split('[').next().unwrap_or_default().to_string();
                let rust = format!(
                    "{out}_{}",
                    index
                        .iter()
                        .map(|i| i.to_string())
                        .collect::<Vec<_>>()
                        .join("_")
                );
                let c = fresh(&rust, taken);
                lines.push(Line::Local(c.clone(), std::mem::replace(v, CExpr::Var(c))));
            }
        }
        lines.extend(stores.into_iter().map(|(t, _, v)| Line::Store(t, v)));
        Ok(())
    }
}

/// An angle of a `sin_cos` call with the Rust names of its sine and cosine (`None` for
/// `_`).
type SinCosPair = (CExpr, Vec<Option<String>>);

/// The angles of `let [[s2, c2], …] = sin_cos([q[1], …]);` (`init` bound to `pairs`),
/// each with the Rust names of its sine and cosine (`None` for `_`).
fn sin_cos_pattern(
    init: &Expr,
    pairs: &syn::PatSlice,
    scope: &Scope<'_>,
    fail: &dyn Fn(String) -> EmitError,
) -> Result<Vec<SinCosPair>, EmitError> {
    let angles = match init {
        Expr::Call(call) if matches!(&*call.func, Expr::Path(p) if p.path.is_ident("sin_cos")) => {
            match call.args.first() {
                Some(Expr::Array(a)) if call.args.len() == 1 => a.elems.iter().collect::<Vec<_>>(),
                _ => return Err(fail("a `sin_cos` call without an array".into())),
            }
        }
        _ => {
            return Err(fail(
                "an array pattern bound to other than `sin_cos`".into(),
            ));
        }
    };
    if angles.len() != pairs.elems.len() {
        return Err(fail("a `sin_cos` pattern of another length".into()));
    }
    let angles = angles
        .iter()
        .map(|a| CExpr::from_rust(a, scope))
        .collect::<Result<Vec<_>, _>>()?;
    let mut out = Vec::new();
    for (angle, pair) in angles.into_iter().zip(&pairs.elems) {
        let names_of_pair = match pair {
            Pat::Slice(p) if p.elems.len() == 2 => p
                .elems
                .iter()
                .map(|e| match e {
                    Pat::Ident(i) => Ok(Some(i.ident.to_string())),
                    Pat::Wild(_) => Ok(None),
                    _ => Err(fail("a `sin_cos` pattern of other than names".into())),
                })
                .collect::<Result<Vec<_>, _>>()?,
            _ => return Err(fail("a `sin_cos` pattern of other than pairs".into())),
        };
        out.push((angle, names_of_pair));
    }
    Ok(out)
}

/// The inputs and outputs of the Rust function `sig`: each argument `name: &[f64; n]` or
/// `name: f64` (`_name` when the body does not read it), each returned array (of a tuple
/// too), an output named like an input taking `_out`.
fn arguments(
    sig: &syn::Signature,
    aliases: &Aliases,
    receiver: Option<&Receiver<'_>>,
    fail: &dyn Fn(String) -> EmitError,
) -> Result<(Vec<CArgument>, Vec<CArgument>), EmitError> {
    let mut inputs = Vec::new();
    let mut has_self = false;
    for arg in &sig.inputs {
        match arg {
            syn::FnArg::Receiver(_) => has_self = true,
            syn::FnArg::Typed(t) => {
                let name = match &*t.pat {
                    Pat::Ident(i) => i.ident.to_string(),
                    _ => return Err(fail("an argument that is not a plain name".into())),
                };
                let name = name.trim_start_matches('_').to_string();
                let shape = shape_of(&t.ty, aliases)
                    .ok_or_else(|| fail(format!("argument `{name}` is not an f64 array")))?;
                inputs.push(CArgument { name, shape });
            }
        }
    }
    if has_self != receiver.is_some() {
        return Err(fail("a method outside a parameter struct".into()));
    }
    // Outputs: the returned array, or each array of a returned tuple.
    let returned: Vec<&Type> = match &sig.output {
        syn::ReturnType::Type(_, ty) => match &**ty {
            Type::Tuple(t) => t.elems.iter().collect(),
            ty => vec![ty],
        },
        syn::ReturnType::Default => return Err(fail("no returned value".into())),
    };
    let output_names = names::outputs(&sig.ident.to_string(), returned.len());
    let mut outputs = Vec::new();
    for (ty, name) in returned.iter().zip(output_names) {
        let shape = shape_of(ty, aliases)
            .filter(|s| !s.is_empty())
            .ok_or_else(|| fail("a returned value that is not an f64 array".into()))?;
        let name = if inputs.iter().any(|i| i.name == name) {
            format!("{name}_out")
        } else {
            name
        };
        outputs.push(CArgument { name, shape });
    }
    Ok((inputs, outputs))
}

/// The prototype and the definition of the C function `c_name` with the body `lines`,
/// the never-read arguments `unread` cast to void.
fn text(
    c_name: &str,
    doc: &str,
    receiver: Option<&Receiver<'_>>,
    inputs: &[CArgument],
    outputs: &[CArgument],
    unread: &[String],
    lines: &[Line],
) -> (String, String) {
    let mut params = Vec::new();
    if let Some(r) = receiver {
        params.push(format!("const {} *{}", r.ty, r.name));
    }
    params.extend(inputs.iter().map(|a| declarator(&a.name, &a.shape, true)));
    params.extend(outputs.iter().map(|a| declarator(&a.name, &a.shape, false)));
    let params = if params.is_empty() {
        "void".to_string()
    } else {
        params.join(", ")
    };
    let prototype = format!("void {c_name}({params})");
    let mut def = comment(&function_doc(doc, outputs), "");
    def.push_str(&prototype);
    def.push_str("\n{\n");
    for a in unread {
        def.push_str(&format!("    (void){a};\n"));
    }
    let mut k = 0;
    while k < lines.len() {
        match &lines[k] {
            Line::SinCos { .. } => {
                // One declaration for a run of angles, then one call per angle.
                let start = k;
                while k < lines.len() && matches!(lines[k], Line::SinCos { .. }) {
                    k += 1;
                }
                let run = &lines[start..k];
                let declared: Vec<String> = run
                    .iter()
                    .filter_map(|l| match l {
                        Line::SinCos { sin, cos, .. } => Some(format!("{sin}, {cos}")),
                        _ => None,
                    })
                    .collect();
                def.push_str(&format!("    double {};\n", declared.join(", ")));
                for l in run {
                    if let Line::SinCos { angle, sin, cos } = l {
                        def.push_str(&format!(
                            "    sin_cos({}, &{sin}, &{cos});\n",
                            angle.render()
                        ));
                    }
                }
                continue;
            }
            Line::Local(name, v) => {
                def.push_str(&format!("    const double {name} = {};\n", v.render()));
            }
            Line::Store(target, v) => {
                def.push_str(&format!("    {target} = {};\n", v.render()));
            }
        }
        k += 1;
    }
    def.push_str("}\n");
    (prototype, def)
}

/// A C name for the Rust local `rust`: the same unless C reserves it or it is taken, then
/// with underscores appended; recorded in `taken`.
fn fresh(rust: &str, taken: &mut BTreeSet<String>) -> String {
    let mut c = rust.to_string();
    while names::is_reserved(&c) || taken.contains(&c) {
        c.push('_');
    }
    taken.insert(c.clone());
    c
}

/// The function's comment: the Rust doc, then where each output goes.
pub fn function_doc(doc: &str, outputs: &[CArgument]) -> String {
    let shapes: Vec<String> = outputs
        .iter()
        .map(|o| {
            let dims: Vec<String> = o.shape.iter().map(|d| d.to_string()).collect();
            format!("`{}` ({})", o.name, dims.join(" × "))
        })
        .collect();
    let layout = if outputs.iter().any(|o| o.shape.len() == 2) {
        ", matrices row-major (`M[i][j]` is row i, column j)"
    } else {
        ""
    };
    format!("{doc}\n\nWrites {}{layout}.", shapes.join(", "))
}

/// The entries of the nested array literal `e` of shape `shape`, with their indices.
fn flatten<'e>(
    e: &'e Expr,
    shape: &[usize],
    index: &mut Vec<usize>,
    out: &mut Vec<(Vec<usize>, &'e Expr)>,
) -> Result<(), String> {
    let e = match e {
        Expr::Paren(p) => &*p.expr,
        e => e,
    };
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
