//! Errors from reading a geometry file: where the problem is (file, line, field) and what it is.

use std::fmt;

/// One problem found in a geometry file, located as precisely as the file allows.
///
/// Displays as `SOURCE:LINE: FIELD: PROBLEM`, e.g.
/// `geometry.toml:14: links[2].mass: must be positive, got -1 lbm`; the line is left out
/// when it is not known and the field when the problem concerns the whole document (a
/// TOML syntax error). Values in the message are in the units the file declared.
#[derive(Debug, thiserror::Error)]
#[error("{source_name}{}: {}{problem}", LineSuffix(.line), FieldPrefix(.field))]
pub struct GeometryError {
    /// Where the text came from: the file path, or `<embedded VCUUV>` for the built-in file.
    pub source_name: String,
    /// 1-based line of the offending key, value or table header, when known.
    pub line: Option<usize>,
    /// Path of the offending field, e.g. `links[2].mass`, `depth.x[3]`, `units.mass`; array
    /// indices are 0-based positions in the file (`links[0]` is the thesis's link 1). Empty
    /// when the problem concerns the document as a whole.
    pub field: String,
    /// What is wrong.
    pub problem: Problem,
}

/// What is wrong with a geometry file. Numbers are in the units the file declared for the
/// field; `unit` is the symbol of that unit (empty for dimensionless quantities).
#[derive(Debug, thiserror::Error)]
pub enum Problem {
    /// The file could not be read (missing, unreadable, not UTF-8).
    #[error("cannot read the file: {0}")]
    Unreadable(std::io::Error),
    /// The text is not valid TOML; the message is the TOML parser's.
    #[error("invalid TOML: {0}")]
    Syntax(String),
    /// The TOML is valid but does not fit the format: an unknown key, a value of the wrong
    /// type, an array of the wrong length. The message is the deserializer's.
    #[error("{0}")]
    Schema(String),
    /// A required key or table is absent.
    #[error("missing (required)")]
    Missing,
    /// A text value that must not be empty is empty.
    #[error("must not be empty")]
    Empty,
    /// A number is NaN or infinite.
    #[error("must be a finite number, got {}", Number(*.0))]
    NotFinite(f64),
    /// A finite number whose SI value (after unit conversion, or for the gait speed after
    /// multiplying by the body length) overflows the floating-point range.
    #[error("is too large: its SI value overflows, got {}", WithUnit(*.value, .unit))]
    Overflow {
        /// The value found, in the file's unit.
        value: f64,
        /// The file's unit symbol.
        unit: String,
    },
    /// A quantity that must be strictly positive is zero or negative.
    #[error("must be positive, got {}", WithUnit(*.value, .unit))]
    NotPositive {
        /// The value found, in the file's unit.
        value: f64,
        /// The file's unit symbol.
        unit: String,
    },
    /// A quantity that must be zero or positive is negative.
    #[error("must not be negative, got {}", WithUnit(*.value, .unit))]
    Negative {
        /// The value found, in the file's unit.
        value: f64,
        /// The file's unit symbol.
        unit: String,
    },
    /// A link's centroid is not between its proximal and distal joints.
    #[error(
        "must lie on the link, between 0 and its length {}, got {}",
        WithUnit(*.length, .unit),
        WithUnit(*.value, .unit)
    )]
    CentroidOutsideLink {
        /// The centroid distance found, in the file's length unit.
        value: f64,
        /// The link's length, in the file's length unit.
        length: f64,
        /// The file's length unit symbol.
        unit: String,
    },
    /// A unit or mode name is not one of the accepted spellings.
    #[error("\"{got}\" is not one of {}", Choices(.expected))]
    UnknownName {
        /// The text found.
        got: String,
        /// The accepted spellings.
        expected: &'static [&'static str],
    },
    /// An attachment point is not a pair `[x, y]`.
    #[error("must be a point [x, y], got {0} numbers")]
    NotAPoint(usize),
    /// The `links` array is empty.
    #[error("the vehicle needs at least one link")]
    NoLinks,
    /// The depth table has fewer than two knots.
    #[error("the depth table needs at least two knots, got {0}")]
    TooFewKnots(usize),
    /// `depth.x` and `depth.s` have different lengths.
    #[error("depth.x has {x} entries but depth.s has {s}; they must pair up")]
    DepthLengthMismatch {
        /// Number of knot positions.
        x: usize,
        /// Number of depths.
        s: usize,
    },
    /// A knot position is not greater than the one before it.
    #[error(
        "knot positions must be strictly increasing, got {} after {}",
        WithUnit(*.value, .unit),
        WithUnit(*.previous, .unit)
    )]
    NotIncreasing {
        /// The preceding knot position, in the file's length unit.
        previous: f64,
        /// This knot position, in the file's length unit.
        value: f64,
        /// The file's length unit symbol.
        unit: String,
    },
    /// The first knot lies aft of joint 1, so the profile does not cover the first link.
    #[error(
        "the first knot must be at or before joint 1 (x ≤ 0) to cover the tail, got {}",
        WithUnit(*.value, .unit)
    )]
    DepthStartsAft {
        /// The first knot position, in the file's length unit.
        value: f64,
        /// The file's length unit symbol.
        unit: String,
    },
    /// The last knot lies before the tail tip, so the profile does not cover the last link.
    #[error(
        "the last knot must be at or beyond the tail tip at {} (the sum of the link lengths), got {}",
        WithUnit(*.tip, .unit),
        WithUnit(*.value, .unit)
    )]
    DepthEndsShort {
        /// The last knot position, in the file's length unit.
        value: f64,
        /// Distance from joint 1 to the tail tip, in the file's length unit.
        tip: f64,
        /// The file's length unit symbol.
        unit: String,
    },
    /// The file has no `[depth]` table and the default (VCUUV) profile is shorter than its tail.
    #[error(
        "no [depth] table, and the default VCUUV depth profile covers only {} aft of joint 1 \
         while the links reach {}; add a [depth] table",
        WithUnit(*.covered, .unit),
        WithUnit(*.tip, .unit)
    )]
    DefaultDepthTooShort {
        /// Extent of the default profile aft of joint 1, in the file's length unit.
        covered: f64,
        /// Distance from joint 1 to the tail tip, in the file's length unit.
        tip: f64,
        /// The file's length unit symbol.
        unit: String,
    },
    /// The number of cylinders differs from the number of links (one cylinder per joint).
    #[error("there must be one cylinder per link: {links} links but {cylinders} cylinders")]
    CylinderCount {
        /// Number of cylinders in the file.
        cylinders: usize,
        /// Number of links in the file.
        links: usize,
    },
    /// An `[actuators]` array does not have one entry per link.
    #[error("there must be one value per joint: {links} links but {values} values")]
    ActuatorCount {
        /// Number of values in the array.
        values: usize,
        /// Number of links in the file.
        links: usize,
    },
    /// `[actuators]` has no `torque_limit` and the file has no `[hydraulics]` to give one.
    #[error(
        "missing (required without a [hydraulics] table, whose cylinders would otherwise \
         give the torque limits)"
    )]
    TorqueLimitMissing,
    /// A cylinder's rod is not thinner than its bore.
    #[error(
        "the rod must be thinner than the bore {}, got {}",
        WithUnit(*.bore, .unit),
        WithUnit(*.rod, .unit)
    )]
    RodNotThinnerThanBore {
        /// Rod diameter, in the file's length unit.
        rod: f64,
        /// Bore diameter, in the file's length unit.
        bore: f64,
        /// The file's length unit symbol.
        unit: String,
    },
}

/// Formats `:LINE` when the line is known.
struct LineSuffix<'a>(&'a Option<usize>);

impl fmt::Display for LineSuffix<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(line) => write!(f, ":{line}"),
            None => Ok(()),
        }
    }
}

/// Formats `FIELD: ` when there is a field.
struct FieldPrefix<'a>(&'a str);

impl fmt::Display for FieldPrefix<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            Ok(())
        } else {
            write!(f, "{}: ", self.0)
        }
    }
}

/// Formats a number followed by its unit symbol, if any.
struct WithUnit<'a>(f64, &'a str);

impl fmt::Display for WithUnit<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.1.is_empty() {
            write!(f, "{}", Number(self.0))
        } else {
            write!(f, "{} {}", Number(self.0), self.1)
        }
    }
}

/// Formats a number the way a person would type it: shortest round-trip decimal
/// (`-1`, `0.375`), switching to exponent form (`1e306`, `2.5e-9`) for magnitudes
/// ≥ 1e15 or < 1e-6 that would otherwise print as long runs of zeros.
struct Number(f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a.is_finite() && a != 0.0 && !(1e-6..1e15).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// Formats a list of accepted spellings as `"a", "b" or "c"`.
struct Choices<'a>(&'a [&'a str]);

impl fmt::Display for Choices<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, choice) in self.0.iter().enumerate() {
            let sep = match i {
                0 => "",
                _ if i + 1 == self.0.len() => " or ",
                _ => ", ",
            };
            write!(f, "{sep}\"{choice}\"")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The display format is exactly the one FORMAT.md specifies.
    #[test]
    fn display_layout() {
        let e = GeometryError {
            source_name: "geometry.toml".into(),
            line: Some(14),
            field: "links[2].mass".into(),
            problem: Problem::NotPositive {
                value: -1.0,
                unit: "lbm".into(),
            },
        };
        assert_eq!(
            e.to_string(),
            "geometry.toml:14: links[2].mass: must be positive, got -1 lbm"
        );
        let e = GeometryError {
            source_name: "g.toml".into(),
            line: None,
            field: String::new(),
            problem: Problem::Syntax("oops".into()),
        };
        assert_eq!(e.to_string(), "g.toml: invalid TOML: oops");
        let e = GeometryError {
            source_name: "g.toml".into(),
            line: Some(2),
            field: "units.mass".into(),
            problem: Problem::UnknownName {
                got: "lb".into(),
                expected: &["kg", "lbm", "slug"],
            },
        };
        assert_eq!(
            e.to_string(),
            "g.toml:2: units.mass: \"lb\" is not one of \"kg\", \"lbm\" or \"slug\""
        );
        let e = GeometryError {
            source_name: "g.toml".into(),
            line: Some(3),
            field: "hydraulics.system_pressure".into(),
            problem: Problem::Overflow {
                value: 1e306,
                unit: "psi".into(),
            },
        };
        assert_eq!(
            e.to_string(),
            "g.toml:3: hydraulics.system_pressure: is too large: its SI value overflows, \
             got 1e306 psi"
        );
    }
}
