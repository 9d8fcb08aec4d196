//! The module's implementation of the `Dynamics` interface: the array functions behind
//! slices, on the unit struct `Model` (baked) or on `Params` (run time).

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// `impl Dynamics` for the module: on the unit struct `Model` (baked) or on `Params` (run
/// time), each method a shape check of the slices and a call of the array function.
pub(crate) fn interface_impl(
    support: &TokenStream,
    runtime: bool,
    module: &str,
    derivatives: bool,
    loads: bool,
) -> TokenStream {
    let ty = if runtime {
        quote!(Params)
    } else {
        quote!(Model)
    };
    let call = |f: &str, args: &[&str]| array_call(support, runtime, f, args);
    let method = |f: &str, args: &[&str], out: &str, put: &str| -> TokenStream {
        let (name, c) = (format_ident!("{f}"), call(f, args));
        let (o, put) = (format_ident!("{out}"), format_ident!("{put}"));
        let params = args.iter().map(|a| {
            let a = format_ident!("{a}");
            quote!(#a: &[f64])
        });
        quote! {
            #[inline]
            #[track_caller]
            fn #name(&self, #(#params,)* #o: &mut [f64]) {
                #support::shape::#put(&#c, #o)
            }
        }
    };
    let methods = [
        method("inertia", &["q"], "h", "put_matrix"),
        method("coriolis", &["q", "qd"], "c", "put_vector"),
        method("coriolis_matrix", &["q", "qd"], "cm", "put_matrix"),
        method("inverse_dynamics", &["q", "qd", "qdd"], "tau", "put_vector"),
        method(
            "inverse_dynamics_hydro",
            &["q", "qd", "qdd"],
            "tau",
            "put_vector",
        ),
        method("forward_dynamics", &["q", "qd", "tau"], "qdd", "put_vector"),
        method(
            "forward_dynamics_hydro",
            &["q", "qd", "tau"],
            "qdd",
            "put_vector",
        ),
        method(
            "forward_dynamics_linear",
            &["q", "qd", "tau"],
            "qdd",
            "put_vector",
        ),
        method("mass_linear", &[], "m", "put_matrix"),
    ];
    let (both, hydro, state_space) = (
        call("inertia_and_coriolis", &["q", "qd"]),
        call("hydro", &[]),
        call("state_space", &[]),
    );
    // A module that folds in loads (baked only) also overrides the interface's zero
    // defaults for them.
    let load_methods = if loads {
        let damping = quote! {
            #[inline]
            #[track_caller]
            fn joint_damping(&self, d: &mut [f64]) {
                #support::shape::put_vector(&JOINT_DAMPING, d)
            }
        };
        [
            method("gravity", &["q"], "g", "put_vector"),
            method("gravity_stiffness", &["q"], "k", "put_matrix"),
            method("joint_friction", &["qd"], "f", "put_vector"),
            damping,
        ]
        .into_iter()
        .collect()
    } else {
        TokenStream::new()
    };
    let derivative_methods = if derivatives {
        derivative_methods(support, runtime)
    } else {
        TokenStream::new()
    };
    let evaluator = format!(
        "generated module `{module}` ({})",
        if runtime {
            "run-time parameters"
        } else {
            "baked parameters"
        }
    );
    let unit = (!runtime).then(|| {
        quote! {
            /// The module's dynamics as a value of the `Dynamics` interface (the functions
            /// above behind slices).
            #[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
            pub struct Model;
        }
    });
    quote! {
        #unit
        impl #support::Dynamics for #ty {
            #[inline]
            fn links(&self) -> usize {
                LINKS
            }
            fn evaluator(&self) -> &str {
                #evaluator
            }
            #(#methods)*
            #[inline]
            #[track_caller]
            fn inertia_and_coriolis(&self, q: &[f64], qd: &[f64], h: &mut [f64], c: &mut [f64]) {
                let (hm, cv) = #both;
                #support::shape::put_matrix(&hm, h);
                #support::shape::put_vector(&cv, c);
            }
            #[inline]
            #[track_caller]
            fn hydro(&self, lambda: &mut [f64], omega: &mut [f64], stiffness: &mut [f64]) {
                let (l, o, e) = #hydro;
                #support::shape::put_matrix(&l, lambda);
                #support::shape::put_matrix(&o, omega);
                #support::shape::put_matrix(&e, stiffness);
            }
            #[inline]
            #[track_caller]
            fn state_space(&self, a: &mut [f64], b: &mut [f64]) {
                let (am, bm) = #state_space;
                #support::shape::put_matrix(&am, a);
                #support::shape::put_matrix(&bm, b);
            }
            #derivative_methods
            #load_methods
        }
    }
}

/// A call of the array function `f` with the slices `args` as arrays (shape-checked): on
/// `self` at run time.
fn array_call(support: &TokenStream, runtime: bool, f: &str, args: &[&str]) -> TokenStream {
    let f = format_ident!("{f}");
    let args = args.iter().map(|a| {
        let a = format_ident!("{a}");
        quote!(#support::shape::array(#a))
    });
    if runtime {
        quote!(Params::#f(self, #(#args),*))
    } else {
        quote!(#f(#(#args),*))
    }
}

/// The interface's derivative methods: the inverse-dynamics derivatives of the general
/// path and the composed forward-dynamics derivatives, behind slices.
fn derivative_methods(support: &TokenStream, runtime: bool) -> TokenStream {
    let call = |f: &str, args: &[&str]| array_call(support, runtime, f, args);
    let inverse = |f: &str| {
        let (name, c) = (format_ident!("{f}"), call(f, &["q", "qd", "qdd"]));
        quote! {
            #[inline]
            #[track_caller]
            fn #name(&self, q: &[f64], qd: &[f64], qdd: &[f64], dtau_dq: &mut [f64], dtau_dqd: &mut [f64]) {
                let (a, b) = #c;
                #support::shape::put_matrix(&a, dtau_dq);
                #support::shape::put_matrix(&b, dtau_dqd);
            }
        }
    };
    let forward = |f: &str| {
        let (name, c) = (format_ident!("{f}"), call(f, &["q", "qd", "tau"]));
        quote! {
            #[inline]
            #[track_caller]
            #[allow(clippy::too_many_arguments)]
            fn #name(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64], dqdd_dq: &mut [f64], dqdd_dqd: &mut [f64], dqdd_dtau: &mut [f64]) {
                let (x, a, b, m) = #c;
                #support::shape::put_vector(&x, qdd);
                #support::shape::put_matrix(&a, dqdd_dq);
                #support::shape::put_matrix(&b, dqdd_dqd);
                #support::shape::put_matrix(&m, dqdd_dtau);
            }
        }
    };
    [
        inverse("inverse_dynamics_derivatives"),
        inverse("inverse_dynamics_hydro_derivatives"),
        forward("forward_dynamics_derivatives"),
        forward("forward_dynamics_hydro_derivatives"),
    ]
    .into_iter()
    .collect()
}
