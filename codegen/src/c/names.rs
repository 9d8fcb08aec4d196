//! Names in the emitted C: the output arguments of each function, and the identifiers a
//! C file may not use for its locals (keywords, and the names `<math.h>` declares, which a
//! local would shadow under `-Wshadow`).

/// The output arguments of the function the Rust module calls `rust_name`, one per
/// returned array, named after the quantity (`H`, `c`, `tau`, …; docs/generator.md §17).
/// A function this table does not know gets `out` (one array) or `out1`, `out2`, …, so a
/// new function of the Rust emission needs no entry here to have its C counterpart.
pub fn outputs(rust_name: &str, count: usize) -> Vec<String> {
    let base = rust_name.strip_suffix("_general").unwrap_or(rust_name);
    let known: &[&str] = match base {
        "inertia" => &["H"],
        "coriolis" => &["c"],
        "inertia_and_coriolis" => &["H", "c"],
        "coriolis_matrix" => &["C"],
        "hydro" => &["Lambda", "Omega", "E"],
        "mass_linear" => &["M"],
        "state_space" => &["A", "B"],
        "inverse_dynamics" | "inverse_dynamics_hydro" => &["tau"],
        "forward_dynamics" | "forward_dynamics_hydro" | "forward_dynamics_linear" => &["qdd"],
        "inverse_dynamics_derivatives" | "inverse_dynamics_hydro_derivatives" => {
            &["dtau_dq", "dtau_dqd"]
        }
        "forward_dynamics_derivatives" | "forward_dynamics_hydro_derivatives" => {
            &["qdd", "dqdd_dq", "dqdd_dqd", "dqdd_dtau"]
        }
        "regressor" => &["Y"],
        "base_regressor" => &["Y_B"],
        "floating_inertia" => &["H_f"],
        "floating_coriolis" => &["c_f"],
        "gravity" => &["g"],
        "gravity_stiffness" => &["dg_dq"],
        "joint_friction" => &["friction"],
        _ => &[],
    };
    if known.len() == count {
        known.iter().map(|s| s.to_string()).collect()
    } else if count == 1 {
        vec!["out".to_string()]
    } else {
        (1..=count).map(|k| format!("out{k}")).collect()
    }
}

/// C99's keywords.
const KEYWORDS: [&str; 37] = [
    "auto",
    "break",
    "case",
    "char",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extern",
    "float",
    "for",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "struct",
    "switch",
    "typedef",
    "union",
    "unsigned",
    "void",
    "volatile",
    "while",
    "_Bool",
    "_Complex",
    "_Imaginary",
];

/// Functions and objects `<math.h>` declares (C99, and the XSI/GNU extensions glibc adds in
/// its default mode, such as the Bessel functions `j0`, `y1`), without their `f`/`l`
/// variants, which [`is_reserved`] covers.
const MATH: [&str; 72] = [
    "acos",
    "asin",
    "atan",
    "atan2",
    "cos",
    "sin",
    "tan",
    "cosh",
    "sinh",
    "tanh",
    "acosh",
    "asinh",
    "atanh",
    "exp",
    "exp2",
    "expm1",
    "exp10",
    "frexp",
    "ilogb",
    "ldexp",
    "log",
    "log10",
    "log1p",
    "log2",
    "logb",
    "modf",
    "scalbn",
    "scalbln",
    "scalb",
    "cbrt",
    "fabs",
    "hypot",
    "pow",
    "pow10",
    "sqrt",
    "erf",
    "erfc",
    "lgamma",
    "tgamma",
    "gamma",
    "ceil",
    "floor",
    "nearbyint",
    "rint",
    "lrint",
    "llrint",
    "round",
    "lround",
    "llround",
    "trunc",
    "fmod",
    "remainder",
    "remquo",
    "drem",
    "copysign",
    "nan",
    "nextafter",
    "nexttoward",
    "fdim",
    "fmax",
    "fmin",
    "fma",
    "j0",
    "j1",
    "jn",
    "y0",
    "y1",
    "yn",
    "signgam",
    "significand",
    "sincos",
    "finite",
];

/// The emitted file's own helpers and fixed names, which no local may take.
pub const HELPERS: [&str; 6] = [
    "mul_add",
    "mul_sub",
    "neg_mul_add",
    "sin_cos",
    "params",
    "error",
];

/// Whether `name` may not name a local of the emitted C: a keyword, a `<math.h>` name (or
/// its `f`/`l` variant), a helper of the file, or a name reserved to the implementation.
pub fn is_reserved(name: &str) -> bool {
    let stem = name
        .strip_suffix('f')
        .or_else(|| name.strip_suffix('l'))
        .unwrap_or(name);
    KEYWORDS.contains(&name)
        || MATH.contains(&name)
        || MATH.contains(&stem)
        || HELPERS.contains(&name)
        || name.starts_with("__")
        || (name.starts_with('_') && name.chars().nth(1).is_some_and(|c| c.is_ascii_uppercase()))
        || name.starts_with("is")
        || name.starts_with("FP_")
}

/// Whether `name` is an identifier C accepts for a module prefix: ASCII letters, digits
/// and underscores, not starting with a digit, not a keyword.
pub fn is_c_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !KEYWORDS.contains(&name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_functions_name_their_quantities_and_new_ones_get_placeholders() {
        assert_eq!(outputs("inertia_and_coriolis", 2), ["H", "c"]);
        assert_eq!(outputs("hydro", 3), ["Lambda", "Omega", "E"]);
        assert_eq!(outputs("coriolis_general", 1), ["c"]);
        assert_eq!(outputs("some_new_function", 1), ["out"]);
        assert_eq!(outputs("some_new_function", 2), ["out1", "out2"]);
    }

    #[test]
    fn reserved_names_are_caught() {
        for n in [
            "y1", "j0", "gamma", "sinf", "int", "fma", "isnan", "__x", "_Y",
        ] {
            assert!(is_reserved(n), "{n}");
        }
        for n in ["y2", "x1", "h1_1", "s2_3", "pk0", "t12", "e0", "ctheta1"] {
            assert!(!is_reserved(n), "{n}");
        }
        assert!(is_c_identifier("tail") && is_c_identifier("chain_3"));
        assert!(!is_c_identifier("3tail") && !is_c_identifier("double") && !is_c_identifier("a-b"));
    }
}
