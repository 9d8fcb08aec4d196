//! The same module in C (docs/generator.md §17): [`emit_c`] emits the Rust module of a
//! [`Request`] and prints that code as C99, so the C has every function the Rust has, with
//! the same subexpressions and the same floating-point operations in the same order.
//!
//! The Rust is the one source: its syntax tree is read back (`syn`) and each public
//! function (`inertia`, …, the general path's `regressor`, `floating_inertia`, any
//! function added later) becomes `<module>_<name>` with the arrays it takes as `const
//! double` arguments and the arrays it returns as output arguments; each parameter struct
//! (`Params`, `FloatingParams`) becomes `<module>_params` with an init function. Nothing is
//! derived or optimized again, so the operation counts are the Rust's (checked per
//! function). A construct the translation does not know is an [`EmitError`] naming the
//! function, never a function silently left out. Not translated: the eight-state `_x8`
//! variants (each lane is the scalar function; a C caller loops), the `Dynamics` trait
//! implementation, and the module's private helpers (the C file has its own: `mul_add` and
//! kin by C99's `fma`, `sin_cos` by the Rust kernels' reduction and polynomials in C).

mod expr;
mod function;
mod names;
mod params;
mod text;

use crate::{EmitError, OpCount, ParamMode, Request, Support};
use function::{Aliases, Receiver};
use std::collections::BTreeSet;
use text::comment;

/// An array argument of an emitted C function: its name and shape (`[]` a scalar
/// `double`, `[n]` a vector, `[r, c]` a row-major matrix).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CArgument {
    /// The C name (`q`, `H`).
    pub name: String,
    /// Dimensions, outer first.
    pub shape: Vec<usize>,
}

/// One emitted C function.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CFunction {
    /// The C name, `<module>_<rust_name>`.
    pub name: String,
    /// The Rust function it is the counterpart of.
    pub rust_name: String,
    /// The parameter struct it reads through its first argument `params` (run-time mode),
    /// by C type name.
    pub method_of: Option<String>,
    /// The inputs in order (`q`, `qd`, `qdd` or `tau`, `u`), after `params`.
    pub inputs: Vec<CArgument>,
    /// The outputs in order, after the inputs.
    pub outputs: Vec<CArgument>,
    /// Floating-point operations per call, counted on the C (equal to the Rust's).
    pub ops: OpCount,
}

/// An argument of a parameter struct's init function, in the C order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InitArgument {
    /// `const fishdyn_link links[N]` (SI).
    Links,
    /// `const fishdyn_moments moments[N]` (SI).
    Moments,
    /// `double speed`, the swimming speed U, m/s.
    Speed,
    /// `const fishdyn_forebody *forebody` (SI).
    Forebody,
}

/// The init function of a parameter struct: `fishdyn_status <ty>_init(<ty> *params,
/// arguments…, fishdyn_params_error *error)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CInit {
    /// The Rust struct (`Params`).
    pub rust_type: String,
    /// The C struct (`chain3_params`).
    pub ty: String,
    /// The init function (`chain3_params_init`).
    pub name: String,
    /// Its arguments between `params` and `error`.
    pub arguments: Vec<InitArgument>,
}

/// What a public constant of the module holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConstantKind {
    /// An integer (`#define`).
    Integer,
    /// One double (`#define`).
    Number,
    /// `extern const double NAME[len]`.
    Numbers(usize),
    /// `extern const char *const NAME[len]`.
    Strings(usize),
}

/// A public constant of the module (`LINKS`, `REGRESSOR_PARAMETERS`, …) as
/// `<MODULE>_<NAME>`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CConstant {
    /// The C name.
    pub name: String,
    /// The Rust name.
    pub rust_name: String,
    /// Its type.
    pub kind: ConstantKind,
}

/// The emitted C: the header, the source and what they contain.
#[derive(Clone, Debug)]
pub struct EmittedC {
    /// `<module>.h`: the declarations.
    pub header: String,
    /// `<module>.c`: the definitions (includes the header by its file name).
    pub source: String,
    /// Every function, in the Rust module's order.
    pub functions: Vec<CFunction>,
    /// The init function of each parameter struct (run-time mode).
    pub inits: Vec<CInit>,
    /// The public constants.
    pub constants: Vec<CConstant>,
}

fn doc_of(attrs: &[syn::Attribute]) -> String {
    let mut lines = Vec::new();
    for a in attrs {
        if let syn::Meta::NameValue(nv) = &a.meta
            && nv.path.is_ident("doc")
            && let syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) = &nv.value
        {
            lines.push(s.value().trim().to_string());
        }
    }
    // Doc lines of one paragraph joined; blank lines kept as paragraph breaks.
    let mut out = String::new();
    for l in lines {
        if l.is_empty() {
            out.push_str("\n\n");
        } else {
            if !out.is_empty() && !out.ends_with('\n') {
                out.push(' ');
            }
            out.push_str(&l);
        }
    }
    out.trim().to_string()
}

fn is_pub(vis: &syn::Visibility) -> bool {
    matches!(vis, syn::Visibility::Public(_))
}

fn c_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A literal number (or its negation) as C text.
fn number(e: &syn::Expr) -> Option<String> {
    match e {
        syn::Expr::Lit(l) => match &l.lit {
            syn::Lit::Float(f) => Some(f.base10_digits().to_string()),
            syn::Lit::Int(i) => Some(i.base10_digits().to_string()),
            _ => None,
        },
        syn::Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => {
            number(&u.expr).map(|n| format!("-{n}"))
        }
        _ => None,
    }
}

/// A public constant as its header declaration and source definition.
fn constant(c: &syn::ItemConst, upper: &str) -> Result<(CConstant, String, String), EmitError> {
    let rust_name = c.ident.to_string();
    let name = format!("{upper}_{rust_name}");
    let doc = doc_of(&c.attrs);
    let fail = || {
        EmitError::Derivation(format!(
            "C emission of the constant `{rust_name}`: a type or value the C emitter does not know"
        ))
    };
    let scalar = |t: &syn::Type| match t {
        syn::Type::Path(p) => p.path.get_ident().map(|i| i.to_string()),
        syn::Type::Reference(r) => match &*r.elem {
            syn::Type::Path(p) => p.path.get_ident().map(|i| format!("&{i}")),
            _ => None,
        },
        _ => None,
    };
    let mut header = comment(&doc, "");
    let mut source = String::new();
    let kind = match &*c.ty {
        syn::Type::Path(_) => {
            let ty = scalar(&c.ty).ok_or_else(fail)?;
            let value = number(&c.expr).ok_or_else(fail)?;
            header.push_str(&format!("#define {name} {value}\n"));
            match ty.as_str() {
                "usize" => ConstantKind::Integer,
                "f64" => ConstantKind::Number,
                _ => return Err(fail()),
            }
        }
        syn::Type::Array(a) => {
            let syn::Expr::Array(values) = &*c.expr else {
                return Err(fail());
            };
            let len = values.elems.len();
            match scalar(&a.elem).as_deref() {
                Some("f64") => {
                    let v = values
                        .elems
                        .iter()
                        .map(|e| number(e).ok_or_else(fail))
                        .collect::<Result<Vec<_>, _>>()?;
                    header.push_str(&format!("extern const double {name}[{len}];\n"));
                    source.push_str(&format!(
                        "const double {name}[{len}] = {{\n    {}\n}};\n",
                        v.join(",\n    ")
                    ));
                    ConstantKind::Numbers(len)
                }
                Some("&str") => {
                    let v = values
                        .elems
                        .iter()
                        .map(|e| match e {
                            syn::Expr::Lit(syn::ExprLit {
                                lit: syn::Lit::Str(s),
                                ..
                            }) => Ok(c_string(&s.value())),
                            _ => Err(fail()),
                        })
                        .collect::<Result<Vec<_>, _>>()?;
                    header.push_str(&format!("extern const char *const {name}[{len}];\n"));
                    source.push_str(&format!(
                        "const char *const {name}[{len}] = {{\n    {}\n}};\n",
                        v.join(",\n    ")
                    ));
                    ConstantKind::Strings(len)
                }
                _ => return Err(fail()),
            }
        }
        _ => return Err(fail()),
    };
    Ok((
        CConstant {
            name,
            rust_name,
            kind,
        },
        header,
        source,
    ))
}

/// The parameter-mode and geometry sentence of the file comment.
fn describe(request: &Request) -> String {
    let mode = match request.params {
        ParamMode::Baked(_) => "baked parameters",
        ParamMode::Runtime => "run-time parameters",
    };
    format!(
        "Dynamics of a {}-link planar chain ({mode}) from {}, generated by fishdyn-codegen {}: \
         the C99 counterpart of the Rust module `{}`, with the same functions computing the same \
         floating-point operations in the same order. Do not edit: regenerate instead.",
        request.links,
        request.origin,
        env!("CARGO_PKG_VERSION"),
        request.module
    )
}

const CONVENTIONS: &str = "All quantities SI; joint angles are relative (theta_i = q_1 + ... + q_i); \
matrices are row-major (`H[i][j]` is row i, column j). Every function writes its outputs and \
nothing else: no allocation, no global state, reentrant; outputs may share memory with inputs. \
Needs only <math.h> (link with -lm).\n\n\
Bit for bit the Rust module's results (the file's sines and cosines are the Rust module's own \
kernels, operation for operation): build without floating-point contraction \
(-ffp-contract=off; the default of GCC with -std=c99, not of Clang, for which this file turns \
it off), and define FISHDYN_NO_FMA exactly when the Rust module was built without FMA (on a \
target without a fused multiply-add, FISHDYN_NO_FMA is also the fast choice). Define \
FISHDYN_SIN_COS(x, s, c) to supply other sines and cosines (stores sin x in *s, cos x in *c).";

/// The types the run-time init functions share across modules (guarded, so several
/// emitted headers can be included together).
const SHARED_TYPES: &str = "#ifndef FISHDYN_SHARED_TYPES
#define FISHDYN_SHARED_TYPES
/* One rigid link, SI: mass (kg, > 0, free-flood water included), inertia about the vertical
   axis through its centroid (kg m^2, > 0), joint-to-joint length (m, > 0), distance from the
   proximal joint to the centroid (m, 0 <= centroid <= length). */
typedef struct fishdyn_link {
    double mass;
    double inertia;
    double length;
    double centroid;
} fishdyn_link;

/* Added-mass moments of one link in its coordinate xi from the proximal joint, SI: m0 =
   integral of m_a (kg), m1 = integral of xi m_a (kg m), m2 = integral of xi^2 m_a (kg m^2),
   m_a at the proximal joint (start) and at the distal end (end), kg/m; all >= 0. */
typedef struct fishdyn_moments {
    double m0;
    double m1;
    double m2;
    double start;
    double end;
} fishdyn_moments;

/* The rigid forebody of a floating base, SI: mass (kg, > 0), inertia about the vertical axis
   through its centroid (kg m^2, > 0), distance from joint 1 forward to its centroid (m, >= 0). */
typedef struct fishdyn_forebody {
    double mass;
    double inertia;
    double centroid;
} fishdyn_forebody;

/* What an init function found: FISHDYN_OK, or the first invalid value. */
typedef enum fishdyn_status {
    FISHDYN_OK = 0,
    FISHDYN_INVALID_LINK = 1,
    FISHDYN_INVALID_MOMENT = 2,
    FISHDYN_INVALID_SPEED = 3,
    FISHDYN_INVALID_FOREBODY = 4,
    FISHDYN_MASS_NOT_POSITIVE_DEFINITE = 5
} fishdyn_status;

/* The details of a status: the 0-based link (-1 for none), the field and its value. */
typedef struct fishdyn_params_error {
    fishdyn_status status;
    int link;
    const char *field;
    double value;
} fishdyn_params_error;
#endif
";

/// The shapes of the module's type aliases (`Matrix` and kin), which signatures name.
fn aliases_of(items: &[syn::Item]) -> Aliases {
    let mut aliases = Aliases::new();
    for item in items {
        if let syn::Item::Type(t) = item
            && let Some(shape) = function::shape_of(&t.ty, &aliases)
        {
            aliases.insert(t.ident.to_string(), shape);
        }
    }
    aliases
}

/// The module's parameter structs (`Params`, `FloatingParams`), by Rust name.
fn structs_of(
    items: &[syn::Item],
    prefix: &str,
    aliases: &Aliases,
) -> Result<std::collections::HashMap<String, params::Struct>, EmitError> {
    let mut structs = std::collections::HashMap::new();
    for item in items {
        if let syn::Item::Struct(s) = item
            && is_pub(&s.vis)
            && !s.fields.is_empty()
        {
            let st = params::structure(s, prefix, doc_of(&s.attrs), aliases)?;
            structs.insert(st.rust.clone(), st);
        }
    }
    Ok(structs)
}

/// The header's typedef of the parameter struct `st` and the prototype of its init
/// function `init` with its comment from `doc`.
fn init_declaration(st: &params::Struct, init: &params::Init, doc: &str) -> String {
    let mut out = String::from("\n");
    out.push_str(&params::typedef(st, &init.init.name));
    out.push('\n');
    out.push_str(&comment(&params::init_doc(doc), ""));
    out.push_str(&init.prototype);
    out.push_str(";\n");
    out
}

/// An error for a parameter struct without its constructor `new` among `inits`.
fn check_constructors(
    structs: &std::collections::HashMap<String, params::Struct>,
    inits: &[CInit],
) -> Result<(), EmitError> {
    for s in structs.values() {
        if !inits.iter().any(|i| i.rust_type == s.rust) {
            return Err(EmitError::Derivation(format!(
                "C emission: the parameter struct `{}` has no constructor `new`",
                s.rust
            )));
        }
    }
    Ok(())
}

/// An error for a public item the C emitter does not know (a private one is the module's
/// own helper and needs no C).
fn refuse_public(item: &syn::Item) -> Result<(), EmitError> {
    let public = match item {
        syn::Item::Fn(f) => is_pub(&f.vis),
        syn::Item::Const(c) => is_pub(&c.vis),
        syn::Item::Static(s) => is_pub(&s.vis),
        syn::Item::Mod(m) => is_pub(&m.vis),
        syn::Item::Enum(e) => is_pub(&e.vis),
        _ => false,
    };
    if public {
        return Err(EmitError::Derivation(format!(
            "C emission: a public item the C emitter does not know: `{}`",
            quote::ToTokens::to_token_stream(item)
                .to_string()
                .chars()
                .take(80)
                .collect::<String>()
        )));
    }
    Ok(())
}

/// The text gathered from the module's items: the header's types and declarations, the
/// source's constants and definitions, and the helpers they call.
struct Pieces {
    header_types: String,
    header_decls: String,
    source_consts: String,
    definitions: String,
    helpers: BTreeSet<String>,
    init_helpers: BTreeSet<String>,
}

/// The header and the source file of `request` from its `pieces`, `has_inits` when it has
/// a parameter struct.
fn files(
    request: &Request,
    comment_lines: &[String],
    header_file: &str,
    has_inits: bool,
    p: &Pieces,
) -> Result<(String, String), EmitError> {
    let upper = request.module.to_ascii_uppercase();
    let n = request.links;
    let mut top = comment_lines.join("\n");
    top.push_str("\n\n");
    top.push_str(&describe(request));
    let guard = format!("FISHDYN_{upper}_H");
    let mut header = comment(&format!("{top}\n\n{CONVENTIONS}"), "");
    header.push_str(&format!("#ifndef {guard}\n#define {guard}\n\n"));
    header.push_str("#ifdef __cplusplus\nextern \"C\" {\n#endif\n");
    if has_inits {
        header.push('\n');
        header.push_str(SHARED_TYPES);
    }
    header.push_str(&p.header_types);
    header.push_str(&p.header_decls);
    header.push_str("\n#ifdef __cplusplus\n}\n#endif\n\n");
    header.push_str(&format!("#endif /* {guard} */\n"));
    let mut source = comment(&top, "");
    source.push_str(&format!(
        "#include \"{header_file}\"\n\n#include <math.h>\n"
    ));
    if has_inits {
        source.push_str("#include <stddef.h>\n#include <stdint.h>\n");
    }
    source.push_str(
        "\n/* The Rust performs no contraction of a*b + c; neither may the C compiler. */\n\
         #if defined(__clang__)\n#pragma STDC FP_CONTRACT OFF\n#endif\n",
    );
    for h in &p.helpers {
        let text = text::helper(h).ok_or_else(|| {
            EmitError::Derivation(format!("C emission: no C helper `{h}` for the bodies"))
        })?;
        source.push('\n');
        source.push_str(text);
    }
    for h in params::HELPERS {
        if p.init_helpers.contains(h) {
            source.push('\n');
            source.push_str(&params::helper(h, n).expect("a listed helper"));
        }
    }
    source.push_str(&p.source_consts);
    source.push_str(&p.definitions);
    Ok((header, source))
}

/// Emits the module of `request` as C: the header and the source, with `comment` (what
/// produced the files) at the top of both, the source including the header as
/// `header_file` (its file name, e.g. `tail.h`).
///
/// # Errors
///
/// What [`crate::emit`] returns; [`EmitError::ModuleName`] for a module name that is not a
/// C identifier; [`EmitError::Derivation`] for emitted Rust the translation does not know
/// (naming the function or constant).
pub fn emit_c(
    request: &Request,
    comment_lines: &[String],
    header_file: &str,
) -> Result<EmittedC, EmitError> {
    let prefix = request.module.clone();
    if !names::is_c_identifier(&prefix) {
        return Err(EmitError::ModuleName(prefix));
    }
    let rust = crate::emit(&request.clone().with_support(Support::Crate))?;
    let file: syn::File = syn::parse2(rust.tokens)
        .map_err(|e| EmitError::Derivation(format!("emitted code does not parse: {e}")))?;
    let items = file
        .items
        .iter()
        .find_map(|i| match i {
            syn::Item::Mod(m) if m.ident == prefix => m.content.as_ref().map(|(_, c)| c),
            _ => None,
        })
        .ok_or_else(|| EmitError::Derivation("the emitted module is missing".into()))?;
    let upper = prefix.to_ascii_uppercase();
    let n = request.links;
    let aliases = aliases_of(items);
    let mut functions = Vec::new();
    let mut inits = Vec::new();
    let mut constants = Vec::new();
    let mut header_decls = String::new();
    let mut header_types = String::new();
    let mut source_consts = String::new();
    let mut definitions = String::new();
    let mut helpers: BTreeSet<String> = BTreeSet::new();
    let mut init_helpers: BTreeSet<String> = BTreeSet::new();
    let structs = structs_of(items, &prefix, &aliases)?;
    let mut add_function = |t: function::Translated,
                            doc: &str,
                            header_decls: &mut String,
                            definitions: &mut String| {
        header_decls.push('\n');
        header_decls.push_str(&comment(
            &function::function_doc(doc, &t.function.outputs),
            "",
        ));
        header_decls.push_str(&t.prototype);
        header_decls.push_str(";\n");
        definitions.push('\n');
        definitions.push_str(&t.definition);
        helpers.extend(t.helpers);
        functions.push(t.function);
    };
    for item in items {
        match item {
            syn::Item::Fn(f) if is_pub(&f.vis) => {
                let name = f.sig.ident.to_string();
                if name.ends_with("_x8") {
                    continue;
                }
                let doc = doc_of(&f.attrs);
                let t = function::translate(
                    &format!("{prefix}_{name}"),
                    &f.sig,
                    &f.block,
                    &doc,
                    None,
                    &aliases,
                )?;
                add_function(t, &doc, &mut header_decls, &mut definitions);
            }
            syn::Item::Impl(imp) if imp.trait_.is_none() => {
                let ty = match &*imp.self_ty {
                    syn::Type::Path(p) => p.path.get_ident().map(|i| i.to_string()),
                    _ => None,
                }
                .ok_or_else(|| EmitError::Derivation("an impl of an unnamed type".into()))?;
                // The private lane types' impls (`F2`, `F64x8`): nothing of the C's.
                let Some(st) = structs.get(&ty) else { continue };
                for it in &imp.items {
                    let syn::ImplItem::Fn(f) = it else { continue };
                    if !is_pub(&f.vis) {
                        continue;
                    }
                    let name = f.sig.ident.to_string();
                    let doc = doc_of(&f.attrs);
                    if name == "new" {
                        let init = params::init(st, f, &doc, n)?;
                        header_types.push_str(&init_declaration(st, &init, &doc));
                        definitions.push('\n');
                        definitions.push_str(&init.definition);
                        init_helpers.extend(init.helpers);
                        inits.push(init.init);
                        continue;
                    }
                    if name.ends_with("_x8") {
                        continue;
                    }
                    let receiver = Receiver {
                        ty: &st.ty,
                        name: "params",
                    };
                    let t = function::translate(
                        &format!("{prefix}_{name}"),
                        &f.sig,
                        &f.block,
                        &doc,
                        Some(&receiver),
                        &aliases,
                    )?;
                    add_function(t, &doc, &mut header_decls, &mut definitions);
                }
            }
            syn::Item::Const(c) if is_pub(&c.vis) => {
                let (k, h, s) = constant(c, &upper)?;
                header_types.push('\n');
                header_types.push_str(&h);
                if !s.is_empty() {
                    source_consts.push('\n');
                    source_consts.push_str(&s);
                }
                constants.push(k);
            }
            // The aliases (read above), the parameter structs (with their impl), the unit
            // `Model`, the trait implementation and the private helpers: nothing else.
            syn::Item::Type(_) | syn::Item::Impl(_) | syn::Item::Struct(_) => {}
            item => refuse_public(item)?,
        }
    }
    check_constructors(&structs, &inits)?;
    let (header, source) = files(
        request,
        comment_lines,
        header_file,
        !inits.is_empty(),
        &Pieces {
            header_types,
            header_decls,
            source_consts,
            definitions,
            helpers,
            init_helpers,
        },
    )?;
    Ok(EmittedC {
        header,
        source,
        functions,
        inits,
        constants,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Base, Function};

    fn request(params: ParamMode, links: usize) -> Request {
        Request::new("tail", links, params).with_origin("a test")
    }

    #[test]
    fn every_function_has_a_c_counterpart_with_the_rust_operation_counts() {
        let mut req = request(ParamMode::Runtime, 3);
        req.general = crate::GeneralFunction::ALL.to_vec();
        req.base = Base::Floating(None);
        let rust = crate::emit(&req).unwrap();
        let c = emit_c(&req, &["test".into()], "tail.h").unwrap();
        assert_eq!(rust.stats.len(), c.functions.len());
        for ((name, ops), f) in rust.stats.iter().zip(&c.functions) {
            assert_eq!(name, &f.rust_name);
            assert_eq!(ops, &f.ops, "{name}");
            assert_eq!(f.name, format!("tail_{name}"));
        }
        assert!(c.header.contains(
            "void tail_inertia_and_coriolis(const tail_params *params, const double q[3], const double qd[3], double H[3][3], double c[3]);"
        ));
        assert_eq!(c.inits.len(), 2);
        assert!(c.source.contains("#include \"tail.h\""));
    }

    #[test]
    fn a_baked_module_has_the_documented_signature() {
        let vehicle = geometry::Vehicle::vcuuv();
        let p = crate::Parameters::from_vehicle(&vehicle);
        let mut req = request(ParamMode::Baked(p), 4);
        req.functions = vec![Function::InertiaAndCoriolis, Function::ForwardDynamics];
        let c = emit_c(&req, &[], "tail.h").unwrap();
        assert!(c.header.contains(
            "void tail_inertia_and_coriolis(const double q[4], const double qd[4], double H[4][4], double c[4]);"
        ));
        assert!(c.header.contains(
            "void tail_forward_dynamics(const double q[4], const double qd[4], const double tau[4], double qdd[4]);"
        ));
        assert!(c.header.contains("#define TAIL_LINKS 4"));
        assert!(!c.source.contains("_x8"));
        // With every function and the derivatives: the forward ones too, named like `eval`'s keys.
        req.functions = Function::ALL.to_vec();
        req.general = vec![crate::GeneralFunction::Derivatives];
        let c = emit_c(&req, &[], "tail.h").unwrap();
        assert!(c.header.contains(
            "void tail_forward_dynamics_hydro_derivatives(const double q[4], const double qd[4], const double tau[4], double qdd[4], double dqdd_dq[4][4], double dqdd_dqd[4][4], double dqdd_dtau[4][4]);"
        ), "{}", c.header);
        assert!(c.header.contains(
            "void tail_inverse_dynamics_derivatives(const double q[4], const double qd[4], const double qdd[4], double dtau_dq[4][4], double dtau_dqd[4][4]);"
        ));
    }

    #[test]
    fn a_module_name_c_rejects_is_an_error() {
        let mut req = request(ParamMode::Runtime, 2);
        req.module = "double".into();
        assert!(matches!(
            emit_c(&req, &[], "double.h"),
            Err(EmitError::ModuleName(_))
        ));
    }
}
