//! Why an import failed: the file, the line of the offending element, the element and the
//! reason, printed as one line.

use std::fmt;

use thiserror::Error;

/// An import that was refused, printed as `SOURCE:LINE: ELEMENT: PROBLEM`, for example
/// `arm.urdf:41: joint 'joint_2': is a prismatic joint; only revolute and continuous joints can be imported`.
///
/// `LINE` is the 1-based line of the element's start tag, left out when it is unknown;
/// `ELEMENT` is left out for problems of the whole file (unreadable, not XML, a bad option).
#[derive(Debug, Error)]
pub struct ImportError {
    /// The file path, or whatever name the caller gave the text.
    pub source_name: String,
    /// The line of the element's start tag (1-based), if known.
    pub line: Option<usize>,
    /// The link, joint or robot the problem is about; `None` for the whole file.
    pub element: Option<Element>,
    /// What is wrong (boxed: the names it carries would make every `Result` large).
    #[source]
    pub problem: Box<Problem>,
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source_name)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(element) = &self.element {
            write!(f, ": {element}")?;
        }
        // Messages of the XML parsers may span lines; the error is one line.
        let problem = self.problem.to_string();
        write!(
            f,
            ": {}",
            problem.split_whitespace().collect::<Vec<_>>().join(" ")
        )
    }
}

/// The URDF element an [`ImportError`] is about.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Element {
    /// The `<robot>` as a whole (its tree of links and joints).
    Robot,
    /// A `<link>`, by name.
    Link(String),
    /// A `<joint>`, by name.
    Joint(String),
}

impl fmt::Display for Element {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Element::Robot => write!(f, "robot"),
            Element::Link(name) => write!(f, "link '{name}'"),
            Element::Joint(name) => write!(f, "joint '{name}'"),
        }
    }
}

/// The reason an import was refused. Lengths are in m, masses in kg, inertias in kg·m²,
/// angles in rad: the units of URDF.
#[derive(Debug, Error)]
pub enum Problem {
    /// The file could not be read as UTF-8 text.
    #[error("cannot read the file: {0}")]
    Unreadable(#[source] std::io::Error),
    /// The text is not well-formed XML, or not URDF the parser understands.
    #[error("not a readable URDF: {0}")]
    Parse(String),
    /// An option of the import is out of range.
    #[error("{option} must be a positive finite number, got {value}")]
    InvalidOption {
        /// The option's name as the command line spells it, e.g. `--tip-length`.
        option: &'static str,
        /// The value given.
        value: f64,
    },
    /// The gravity option is negative or not finite.
    #[error("--gravity must be a finite number >= 0 m/s^2, got {0}")]
    InvalidGravity(f64),
    /// Two links, or two joints, have the same name.
    #[error("is declared twice; names must be unique")]
    DuplicateName,
    /// A joint names a parent or child link that the file does not declare.
    #[error("names {role} link '{link}', which the file does not declare")]
    UnknownLink {
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The undeclared link.
        link: String,
    },
    /// A link is the child of more than one joint.
    #[error(
        "is the child of two joints, '{first}' and '{second}'; in a serial chain each link has one parent joint"
    )]
    TwoParents {
        /// The first joint naming the link as child.
        first: String,
        /// The second.
        second: String,
    },
    /// Every link has a parent joint: the joints form a loop.
    #[error(
        "every link is the child of a joint (the joints form a loop); a chain has one root link"
    )]
    NoRoot,
    /// Links not below the root: with one root and one parent per link, they hang in a
    /// loop of joints.
    #[error("links {} are not below the root link '{root}' (their joints form a loop)", quoted(.links))]
    Detached {
        /// The root link.
        root: String,
        /// The links not reached from it.
        links: Vec<String>,
    },
    /// More than one link has no parent joint: the file holds several trees.
    #[error("has {} root links ({}); a serial chain has one", .0.len(), quoted(.0))]
    SeveralRoots(Vec<String>),
    /// A link has more than one child joint.
    #[error("has {} child joints ({}); only a serial chain without branches can be imported", .0.len(), quoted(.0))]
    Branch(Vec<String>),
    /// A joint type other than revolute or continuous (or fixed where fixed is allowed).
    #[error("is a {0} joint; only revolute and continuous joints can be imported")]
    UnsupportedJoint(&'static str),
    /// A joint mimics another, so it does not move independently.
    #[error("mimics joint '{0}'; every joint of the chain must move independently")]
    Mimic(String),
    /// A joint declares negative damping or friction.
    #[error("has {what} {value}; joint damping and friction must be >= 0")]
    NegativeJointDynamics {
        /// `"damping"` (N·m·s/rad) or `"friction"` (N·m).
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The robot has no revolute or continuous joint.
    #[error("has no revolute or continuous joint; there is no chain to import")]
    NoJoints,
    /// A number the import uses is NaN or infinite.
    #[error("{0} is not a finite number")]
    NotFinite(&'static str),
    /// A joint axis of zero length.
    #[error("has a zero axis vector")]
    ZeroAxis,
    /// A joint axis not parallel to the first joint's.
    #[error("turns about an axis {} rad from joint '{reference}''s (tolerance {tolerance} rad); a planar chain needs parallel joint axes", number(*.angle))]
    NotParallel {
        /// The first joint, whose axis is the plane's normal.
        reference: String,
        /// The angle between the two axis lines, rad.
        angle: f64,
        /// The largest angle accepted, rad.
        tolerance: f64,
    },
    /// A joint (or the tip) lies off the straight line of the chain at zero joint angles.
    #[error("lies {} m off the line of the chain at zero joint angles (tolerance {} m); the geometry format needs the chain straight when every joint angle is zero", number(*.offset), number(*.tolerance))]
    OffLine {
        /// The in-plane distance from the line, m.
        offset: f64,
        /// The largest distance accepted, m.
        tolerance: f64,
    },
    /// A joint (or the tip) is not further along the chain than the joint before it.
    #[error("is {} m along the chain from joint '{previous}', so link '{link}' would have no positive length", number(*.distance))]
    NotBeyond {
        /// The joint before.
        previous: String,
        /// The link between them.
        link: String,
        /// The signed distance along the chain, m (≤ 0 or below the tolerance).
        distance: f64,
    },
    /// A negative `<mass>`.
    #[error("has mass {} kg; a mass cannot be negative", number(*.0))]
    NegativeMass(f64),
    /// A negative moment of inertia about the joint axis.
    #[error("has inertia {} kg*m^2 about the joint axis; an inertia cannot be negative", number(*.0))]
    NegativeInertia(f64),
    /// A moving link without mass, even with its fixed children.
    #[error(
        "has no mass: its <inertial> is missing or of mass 0, and the links fixed to it ({folded}) add none; the geometry format needs a positive mass for every moving link"
    )]
    NoMass {
        /// How many fixed links were folded into it.
        folded: usize,
    },
    /// Zero or negative inertia about the joint axis through the centroid.
    #[error("has inertia {} kg*m^2 about the joint axis through its centroid; it must be positive", number(*.0))]
    NotPositiveInertia(f64),
    /// The last link's far end is not marked and no placeholder length can be chosen.
    #[error(
        "is the last link and nothing marks its far end, no shape of it reaches beyond its joint and no placeholder length follows from its centroid; give its length with --tip-length"
    )]
    NoTip,
    /// A one-link chain whose direction cannot be told.
    #[error(
        "is the only link, its tip is given only as a length and its centroid is on its joint, so the direction of the chain is unknown; add a fixed joint from it to a link without <inertial> at its tip"
    )]
    NoDirection,
}

/// `'a', 'b', 'c'`.
fn quoted(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A measured quantity in a message: four significant figures.
fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let rounded: f64 = format!("{x:.3e}").parse().unwrap_or(x);
    if (1e-3..1e5).contains(&rounded.abs()) {
        format!("{rounded}")
    } else {
        format!("{rounded:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_have_four_significant_figures() {
        assert_eq!(number(0.020_000_001), "0.02");
        assert_eq!(number(0.123_456), "0.1235");
        assert_eq!(number(1.835_2e-6), "1.835e-6");
        assert_eq!(number(-2.5), "-2.5");
        assert_eq!(number(0.0), "0");
    }

    #[test]
    fn the_error_is_one_line_with_file_line_element_and_problem() {
        let e = ImportError {
            source_name: "arm.urdf".into(),
            line: Some(41),
            element: Some(Element::Joint("joint_2".into())),
            problem: Box::new(Problem::Parse("a\n  b".into())),
        };
        assert_eq!(
            e.to_string(),
            "arm.urdf:41: joint 'joint_2': not a readable URDF: a b"
        );
        let whole = ImportError {
            source_name: "arm.urdf".into(),
            line: None,
            element: None,
            problem: Box::new(Problem::NoJoints),
        };
        assert!(whole.to_string().starts_with("arm.urdf: has no revolute"));
    }
}
