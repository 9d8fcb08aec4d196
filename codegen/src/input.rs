//! The `planar_chain!` input and its expansion: parsing with spans, reading the
//! geometry file relative to the invoking crate, and turning every problem into a
//! compile error on the offending tokens, followed by a stub module that keeps the
//! caller's uses of the module from cascading into further errors.
//!
//! ```text
//! planar_chain! {
//!     name = vcuuv,                       // module name (required)
//!     geometry = "vcuuv.toml",            // relative to CARGO_MANIFEST_DIR, or:
//!     links = 4,                          // a chain with run-time parameters
//!     params = baked,                     // baked (geometry only) | runtime
//!     functions = [inertia, coriolis],    // default: all
//!     general = [inertia, regressor],     // through the general path: a template matrix
//!                                         // again as `*_general`, a regressor by its name
//!     base = floating,                    // fixed (default) | floating: also the model on a
//!                                         // free forebody, floating_inertia/floating_coriolis
//! }
//! ```
//!
//! `general` lists matrices for the general emission path: the template matrices again
//! (`inertia`, `coriolis`, `coriolis_matrix`, `inverse_dynamics`, `inverse_dynamics_hydro`,
//! emitted as `<name>_general`), and the identification regressors `regressor` and
//! `base_regressor`, emitted under their own names with the swimming speed as an argument
//! (`regressor(q, qd, qdd, u)`) and the constants naming their columns
//! (`REGRESSOR_PARAMETERS`, `BASE_PARAMETERS`, `BASE_FORMULAS`; baked: `SPEED`,
//! `STANDARD_VALUES`, `BASE_VALUES`).

use crate::{Base, Function, ParamMode, Request, emit};
use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote};
use std::path::PathBuf;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{Ident, LitInt, LitStr, Token};

/// One `key = value` of the macro input.
enum Entry {
    Name(Ident),
    Geometry(LitStr),
    Links(LitInt),
    Params(Ident),
    Functions(Punctuated<Ident, Token![,]>),
    General(Punctuated<Ident, Token![,]>),
    Base(Ident),
}

/// The parsed macro input, before validation.
pub struct MacroInput {
    entries: Vec<(Ident, Entry)>,
}

impl Parse for MacroInput {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut entries = Vec::new();
        while !input.is_empty() {
            let key: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            let entry = match key.to_string().as_str() {
                "name" => Entry::Name(input.parse()?),
                "geometry" => Entry::Geometry(input.parse()?),
                "links" => Entry::Links(input.parse()?),
                "params" => Entry::Params(input.parse()?),
                "base" => Entry::Base(input.parse()?),
                "functions" => {
                    let content;
                    syn::bracketed!(content in input);
                    Entry::Functions(content.parse_terminated(Ident::parse, Token![,])?)
                }
                "general" => {
                    let content;
                    syn::bracketed!(content in input);
                    Entry::General(content.parse_terminated(Ident::parse, Token![,])?)
                }
                other => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!(
                            "unknown key `{other}`; expected one of name, geometry, links, params, functions, general, base"
                        ),
                    ));
                }
            };
            entries.push((key, entry));
            if input.is_empty() {
                break;
            }
            input.parse::<Token![,]>()?;
        }
        Ok(MacroInput { entries })
    }
}

/// Collects errors so that every problem of one invocation is reported at once.
#[derive(Default)]
struct Errors(Option<syn::Error>);

impl Errors {
    fn push(&mut self, e: syn::Error) {
        match &mut self.0 {
            Some(all) => all.combine(e),
            None => self.0 = Some(e),
        }
    }
}

/// Reads and validates the geometry file `lit` (relative to `CARGO_MANIFEST_DIR`).
///
/// Errors name the file as the invocation wrote it, not the resolved absolute path: the
/// error sits on that literal, and the message then reads the same wherever the crate
/// and its target directory are.
fn load_geometry(lit: &LitStr) -> syn::Result<(PathBuf, geometry::Vehicle)> {
    let dir = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_default();
    let path = dir.join(lit.value());
    let vehicle = geometry::Vehicle::from_path(&path).map_err(|mut e| {
        e.source_name = lit.value();
        let hint = match e.problem {
            geometry::Problem::Unreadable(_) => {
                " (the path is relative to the directory of the invoking crate's Cargo.toml)"
            }
            _ => "",
        };
        syn::Error::new(lit.span(), format!("invalid geometry: {e}{hint}"))
    })?;
    unsupported(&vehicle).map_or(Ok(()), |why| {
        Err(syn::Error::new(
            lit.span(),
            format!("unsupported geometry {}: {why}", lit.value()),
        ))
    })?;
    Ok((path, vehicle))
}

/// What a geometry states that the emitted modules do not carry, so that baking it would
/// silently drop it: a centroid off its link's line (the loop model carries it), or a
/// placeholder length (the emitted hydrodynamics would use it). Gravity, buoyancy, joint
/// friction and armature are folded in; where they cannot be (run-time parameters) the
/// request's own check refuses them (docs/generator.md §18).
fn unsupported(v: &geometry::Vehicle) -> Option<String> {
    if let Some(k) = v.links.iter().position(|l| l.lateral_centroid != 0.0) {
        return Some(format!(
            "links[{k}].lateral_centroid is not zero; the emitted code carries centroids on \
             the links' lines only (the loop model `models::AnyChain` carries it)"
        ));
    }
    v.require_real_lengths().err().map(|e| e.to_string())
}

fn stub(name: &Ident, runtime: bool) -> TokenStream {
    let fns: Vec<TokenStream> = Function::ALL
        .iter()
        .map(|f| {
            let id = format_ident!("{}", f.name());
            let args: Vec<TokenStream> = match f {
                Function::Hydro | Function::MassLinear | Function::StateSpace => vec![],
                Function::Inertia => vec![quote!(_: &[f64])],
                Function::Coriolis | Function::CoriolisMatrix | Function::InertiaAndCoriolis => {
                    vec![quote!(_: &[f64]), quote!(_: &[f64])]
                }
                _ => vec![quote!(_: &[f64]), quote!(_: &[f64]), quote!(_: &[f64])],
            };
            let recv = if runtime { quote!(&self,) } else { quote!() };
            quote!(pub fn #id(#recv #(#args),*) -> ! { unreachable!("planar_chain! failed to expand") })
        })
        .chain(crate::batch::BATCHED.iter().map(|&f| {
            // The eight-state variants (docs/generator.md §16), so that uses of them do not
            // cascade either.
            let id = format_ident!("{}", crate::batch::name(f));
            let arity = if f == Function::InertiaAndCoriolis { 2 } else { 3 };
            let args = (0..arity).map(|_| quote!(_: &[[f64; 8]]));
            let recv = if runtime { quote!(&self,) } else { quote!() };
            quote!(pub fn #id(#recv #(#args),*) -> ! { unreachable!("planar_chain! failed to expand") })
        }))
        .collect();
    // The floating-base functions (`base = floating`), for the same reason.
    let recv = if runtime { quote!(&self,) } else { quote!() };
    let floating = quote! {
        pub fn floating_inertia(#recv _: &[f64]) -> ! { unreachable!("planar_chain! failed to expand") }
        pub fn floating_coriolis(#recv _: &[f64], _: &[f64]) -> ! { unreachable!("planar_chain! failed to expand") }
    };
    if runtime {
        quote! {
            pub mod #name {
                pub struct Params;
                pub struct ParamsError;
                impl Params {
                    pub fn new<L, M>(_: L, _: M, _: f64) -> Result<Params, ParamsError> { unreachable!("planar_chain! failed to expand") }
                    #(#fns)*
                }
                pub struct FloatingParams;
                impl FloatingParams {
                    pub fn new<F, L>(_: F, _: L) -> Result<FloatingParams, ParamsError> { unreachable!("planar_chain! failed to expand") }
                    #floating
                }
            }
        }
    } else {
        // The load functions of a baked module with gravity or friction, likewise.
        let loads = quote! {
            pub fn gravity(_: &[f64]) -> ! { unreachable!("planar_chain! failed to expand") }
            pub fn gravity_stiffness(_: &[f64]) -> ! { unreachable!("planar_chain! failed to expand") }
            pub fn joint_friction(_: &[f64]) -> ! { unreachable!("planar_chain! failed to expand") }
        };
        quote!(pub mod #name { pub struct Model; #(#fns)* #floating #loads })
    }
}

/// Expands a `planar_chain!` invocation (the proc-macro is a thin shim over this).
pub fn expand(input: TokenStream) -> TokenStream {
    let parsed: MacroInput = match syn::parse2(input) {
        Ok(p) => p,
        Err(e) => return e.to_compile_error(),
    };
    let mut errors = Errors::default();
    let (mut name, mut geometry, mut links, mut params, mut functions, mut general) =
        (None, None, None, None, None, None);
    let mut base = None;
    for (key, entry) in parsed.entries {
        let dup = |errors: &mut Errors| {
            errors.push(syn::Error::new(
                key.span(),
                format!("duplicate key `{key}`"),
            ))
        };
        match entry {
            Entry::Name(v) if name.is_none() => name = Some(v),
            Entry::Geometry(v) if geometry.is_none() => geometry = Some(v),
            Entry::Links(v) if links.is_none() => links = Some(v),
            Entry::Params(v) if params.is_none() => params = Some(v),
            Entry::Functions(v) if functions.is_none() => functions = Some(v),
            Entry::General(v) if general.is_none() => general = Some(v),
            Entry::Base(v) if base.is_none() => base = Some(v),
            _ => dup(&mut errors),
        }
    }
    let name = name.unwrap_or_else(|| {
        errors.push(syn::Error::new(
            Span::call_site(),
            "missing `name = <module name>`",
        ));
        format_ident!("planar_chain_error")
    });
    let runtime = match &params {
        Some(p) if p == "runtime" => true,
        Some(p) if p == "baked" => false,
        Some(p) => {
            errors.push(syn::Error::new(
                p.span(),
                "`params` must be `baked` or `runtime`",
            ));
            links.is_some()
        }
        None => links.is_some(),
    };
    let wanted = named(
        functions.iter().flatten(),
        Function::from_name,
        "unknown function",
        &Function::ALL.map(Function::name),
        &mut errors,
    );
    // `base = floating`: the forebody comes from the geometry when baked, at run time otherwise.
    let floating = match &base {
        Some(b) if b == "floating" => Some(b),
        Some(b) if b == "fixed" => None,
        Some(b) => {
            errors.push(syn::Error::new(
                b.span(),
                "`base` must be `fixed` or `floating`",
            ));
            None
        }
        None => None,
    };
    let general_wanted = named(
        general.iter().flatten(),
        crate::GeneralFunction::from_name,
        "no general-path function",
        &crate::GeneralFunction::ALL.map(crate::GeneralFunction::name),
        &mut errors,
    );
    let wanted = Wanted {
        name: &name,
        runtime,
        functions: wanted,
        general: general_wanted,
        floating,
    };
    let (request, tracked) = match request(geometry.as_ref(), links.as_ref(), &wanted, &mut errors)
    {
        Some((span, request, tracked)) => (Some((span, request)), tracked),
        None => (None, None),
    };
    if let Some(e) = errors.0 {
        let err = e.to_compile_error();
        let stub = stub(&name, runtime);
        return quote!(#err #stub);
    }
    let Some((span, request)) = request else {
        return stub(&name, runtime);
    };
    match emit(&request) {
        Ok(emitted) => {
            let tokens = emitted.tokens;
            match tracked {
                // Make the invoking crate rebuild when the geometry file changes.
                Some(path) => quote! {
                    #tokens
                    const _: &[u8] = include_bytes!(#path);
                },
                None => tokens,
            }
        }
        Err(e) => {
            let err = syn::Error::new(span, e.to_string()).to_compile_error();
            let stub = stub(&name, runtime);
            quote!(#err #stub)
        }
    }
}

/// What an invocation asks for besides its chain: the module name, the parameter mode,
/// the functions and the base.
struct Wanted<'a> {
    name: &'a Ident,
    runtime: bool,
    functions: Vec<Function>,
    general: Vec<crate::GeneralFunction>,
    floating: Option<&'a Ident>,
}

/// The request of an invocation with `geometry` or `links` (exactly one), its span for
/// emission errors, and the geometry file to track; `None` with the problems in `errors`.
fn request(
    geometry: Option<&LitStr>,
    links: Option<&LitInt>,
    wanted: &Wanted<'_>,
    errors: &mut Errors,
) -> Option<(Span, Request, Option<String>)> {
    let mut request = None;
    let mut tracked = None;
    let (name, runtime, floating) = (wanted.name, wanted.runtime, wanted.floating);
    let (general_wanted, wanted) = (&wanted.general, &wanted.functions);
    match (geometry, links) {
        (Some(g), Some(l)) => {
            errors.push(syn::Error::new(
                l.span(),
                "give either `geometry` or `links`, not both",
            ));
            let _ = g;
        }
        (None, None) => errors.push(syn::Error::new(
            Span::call_site(),
            "missing `geometry = \"file.toml\"` or `links = N`",
        )),
        (Some(g), None) => match load_geometry(g) {
            Ok((path, v)) => {
                let n = v.links.len();
                if let (Some(b), None, false) = (floating, v.forebody, runtime) {
                    errors.push(syn::Error::new(
                        b.span(),
                        format!(
                            "`base = floating` with baked parameters needs the forebody's mass, inertia and centroid, and geometry `{}` ({}) has no [forebody] table (geometry/FORMAT.md)",
                            g.value(),
                            v.name
                        ),
                    ));
                }
                let mode = if runtime {
                    ParamMode::Runtime
                } else {
                    ParamMode::Baked(crate::Parameters::from_vehicle(&v))
                };
                tracked = Some(path.to_string_lossy().into_owned());
                request = Some((
                    g.span(),
                    Request::new(name.to_string(), n, mode)
                        .with_functions(wanted.clone())
                        .with_origin(format!("geometry `{}` ({})", g.value(), v.name))
                        .with_general(general_wanted.clone())
                        .with_base(match floating {
                            Some(_) => Base::Floating(v.forebody),
                            None => Base::Fixed,
                        })
                        .with_loads(models::Loads::from_vehicle(&v)),
                ));
            }
            Err(e) => errors.push(e),
        },
        (None, Some(l)) => {
            if !runtime {
                errors.push(syn::Error::new(l.span(), "`params = baked` needs a `geometry` file; a bare link count has run-time parameters"));
            }
            match l.base10_parse::<usize>() {
                Ok(n) if (1..=crate::MAX_LINKS).contains(&n) => {
                    request = Some((
                        l.span(),
                        Request::new(name.to_string(), n, ParamMode::Runtime)
                            .with_functions(wanted.clone())
                            .with_origin(format!("a generic {n}-link chain"))
                            .with_general(general_wanted.clone())
                            .with_base(match floating {
                                Some(_) => Base::Floating(None),
                                None => Base::Fixed,
                            }),
                    ));
                }
                _ => errors.push(syn::Error::new(
                    l.span(),
                    format!("`links` must be an integer from 1 to {}", crate::MAX_LINKS),
                )),
            }
        }
    }
    request.map(|(span, r)| (span, r, tracked))
}

/// The items `names` names (`lookup` finds each by name), an error `unknown` on each
/// other name listing the `available` ones.
fn named<'a, T>(
    names: impl Iterator<Item = &'a Ident>,
    lookup: impl Fn(&str) -> Option<T>,
    unknown: &str,
    available: &[&str],
    errors: &mut Errors,
) -> Vec<T> {
    let mut out = Vec::new();
    for f in names {
        match lookup(&f.to_string()) {
            Some(x) => out.push(x),
            None => errors.push(syn::Error::new(
                f.span(),
                format!("{unknown} `{f}`; available: {}", available.join(", ")),
            )),
        }
    }
    out
}
