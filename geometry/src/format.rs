#![doc = include_str!("../FORMAT.md")]
//!
//! ## Implementation
//!
//! The text is parsed once into a span-carrying TOML tree (`toml::de::DeTable`), which is
//! deserialized into private "raw" structs that mirror the file
//! (`#[serde(deny_unknown_fields)]`, every key optional so that absence is reported by
//! validation, every number wrapped in [`toml::Spanned`] so that validation errors can
//! name a line). If deserialization fails (unknown key, wrong type), the tree is walked to
//! turn the failing byte span into a field path. The raw structs are then validated field
//! by field, in file order, and converted to the SI [`Vehicle`].

use std::cell::OnceCell;
use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::error::{GeometryError, Problem};
use crate::model::{
    Actuators, Attachment, Cylinder, DepthProfile, Drag, Environment, Forebody, Gait, Hydraulics,
    Link, Orientation, Vehicle,
};
use crate::units;
use dynamics::{LinkTerms, Moments};

/// The built-in VCUUV geometry file (thesis units, commented with its sources), ready to
/// print, copy and edit. Parsed by [`Vehicle::vcuuv`].
pub const VCUUV_TOML: &str = include_str!("../vcuuv.toml");

/// Source name used in errors about [`VCUUV_TOML`].
pub const VCUUV_SOURCE_NAME: &str = "<embedded VCUUV>";

/// The VCUUV read as the thesis's Table 2.1 prints it (docs/model.md §14.4): the envelope from
/// joint 1 with c1 and c2 unscaled, an 86 in body, the fin amplitude set by the table's tip
/// excursion and strip theory's added mass. The default before the calibration, kept to set
/// beside it; printed by `fishdyn geometry --example vcuuv-as-printed`, parsed by
/// [`Vehicle::vcuuv_as_printed`].
pub const VCUUV_AS_PRINTED_TOML: &str = include_str!("../vcuuv-as-printed.toml");

/// A small electric-servo robot fish (three links, SI, its own `[gait]` and `[depth]`, an
/// `[actuators]` table and no `[hydraulics]`): the example of FORMAT.md, verbatim, printed by
/// `fishdyn geometry --example servo-robot`.
pub const SERVO_ROBOT_TOML: &str = include_str!("../servo-robot.toml");

/// Relative tolerance with which the depth table must reach the tail tip. The tip is a sum
/// of link lengths and the last knot a number typed separately; both are decimal numbers
/// of a few significant figures, so in binary floating point they can differ by a few ulps
/// (~1e-16 relative) even when they are equal on paper. 1e-9 (1 nm on a 1 m tail) is far
/// above that rounding and far below any physical significance.
const TIP_COVERAGE_RTOL: f64 = 1e-9;

impl Vehicle {
    /// Reads a geometry file from TOML text (format: [`crate::format`]). `source_name`
    /// names the text in errors (typically its path). Tables `[water]`, `[gait]` and
    /// `[depth]` left out of the file take the VCUUV values; `[hydraulics]` left out means
    /// no hydraulic plant, `[actuators]` left out means no stated actuator limits.
    ///
    /// # Errors
    /// The first problem found, located by field path and line: malformed TOML, unknown or
    /// missing keys, non-finite or out-of-range numbers, unknown unit names, an
    /// inconsistent depth table or cylinder list.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Vehicle, GeometryError> {
        Reader::new(text, source_name, Defaults::Vcuuv).vehicle()
    }

    /// Reads a geometry file from disk, as [`Vehicle::from_toml_str`] with the path as the
    /// source name.
    ///
    /// # Errors
    /// [`Problem::Unreadable`] if the file cannot be read as UTF-8 text, otherwise as
    /// [`Vehicle::from_toml_str`].
    pub fn from_path(path: &Path) -> Result<Vehicle, GeometryError> {
        let source_name = path.display().to_string();
        match std::fs::read_to_string(path) {
            Ok(text) => Vehicle::from_toml_str(&text, &source_name),
            Err(io) => Err(GeometryError {
                source_name,
                line: None,
                field: String::new(),
                problem: Problem::Unreadable(io),
            }),
        }
    }

    /// The VCUUV robotic tuna of the thesis, parsed from [`VCUUV_TOML`] (SI).
    ///
    /// # Panics
    /// Only if the embedded file were invalid, which the crate's tests rule out.
    #[must_use]
    pub fn vcuuv() -> Vehicle {
        // The embedded file is a constant of the program, not user input; the tests parse it.
        Reader::new(VCUUV_TOML, VCUUV_SOURCE_NAME, Defaults::Required)
            .vehicle()
            .unwrap_or_else(|e| panic!("the embedded VCUUV geometry is invalid: {e}"))
    }

    /// The VCUUV of the as-printed reading, parsed from [`VCUUV_AS_PRINTED_TOML`] (SI).
    ///
    /// # Panics
    /// Only if the embedded file were invalid, which the crate's tests rule out.
    #[must_use]
    pub fn vcuuv_as_printed() -> Vehicle {
        Reader::new(
            VCUUV_AS_PRINTED_TOML,
            "<embedded VCUUV, as printed>",
            Defaults::Required,
        )
        .vehicle()
        .unwrap_or_else(|e| panic!("the embedded as-printed VCUUV geometry is invalid: {e}"))
    }
}

/// What to do with an absent optional table.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Defaults {
    /// Take the VCUUV's values.
    Vcuuv,
    /// Report the table as missing (used for the embedded file itself, which must be
    /// complete; this also rules out any recursion through [`Vehicle::vcuuv`]).
    Required,
}

// ---------------------------------------------------------------------------------------
// The file as written: every key optional, so that absence is reported by validation with
// a field path and the line of the enclosing table.

/// The whole document.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    name: Option<Spanned<String>>,
    units: Option<Spanned<RawUnits>>,
    water: Option<Spanned<RawWater>>,
    links: Option<Spanned<Vec<Spanned<RawLink>>>>,
    gait: Option<Spanned<RawGait>>,
    depth: Option<Spanned<RawDepth>>,
    hydraulics: Option<Spanned<RawHydraulics>>,
    actuators: Option<Spanned<RawActuators>>,
    forebody: Option<Spanned<RawForebody>>,
    drag: Option<Spanned<RawDrag>>,
    environment: Option<Spanned<RawEnvironment>>,
}

/// `[environment]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEnvironment {
    gravity: Option<Spanned<Vec<Spanned<f64>>>>,
}

/// `[forebody]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawForebody {
    mass: Option<Spanned<f64>>,
    inertia: Option<Spanned<f64>>,
    centroid: Option<Spanned<f64>>,
}

/// `[drag]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDrag {
    axial_coefficient: Option<Spanned<f64>>,
    wetted_area: Option<Spanned<f64>>,
    crossflow_coefficient: Option<Spanned<f64>>,
}

/// `[units]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawUnits {
    mass: Option<Spanned<String>>,
    length: Option<Spanned<String>>,
    inertia: Option<Spanned<String>>,
    angle: Option<Spanned<String>>,
    pressure: Option<Spanned<String>>,
    flow: Option<Spanned<String>>,
    current: Option<Spanned<String>>,
    torque: Option<Spanned<String>>,
}

/// `[water]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWater {
    rho: Option<Spanned<f64>>,
}

/// One `[[links]]` entry.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    mass: Option<Spanned<f64>>,
    inertia: Option<Spanned<f64>>,
    length: Option<Spanned<f64>>,
    centroid: Option<Spanned<f64>>,
    added_mass: Option<Spanned<Vec<Spanned<f64>>>>,
    lateral_centroid: Option<Spanned<f64>>,
    joint_damping: Option<Spanned<f64>>,
    joint_friction: Option<Spanned<f64>>,
    armature: Option<Spanned<f64>>,
    displaced_volume: Option<Spanned<f64>>,
    buoyancy_centroid: Option<Spanned<Vec<Spanned<f64>>>>,
    length_placeholder: Option<bool>,
}

/// `[gait]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGait {
    frequency_hz: Option<Spanned<f64>>,
    speed_body_lengths_per_s: Option<Spanned<f64>>,
    c1: Option<Spanned<f64>>,
    c2: Option<Spanned<f64>>,
    wavelength: Option<Spanned<f64>>,
    body_length: Option<Spanned<f64>>,
    theta0: Option<Spanned<f64>>,
    psi: Option<Spanned<f64>>,
    envelope_origin: Option<Spanned<f64>>,
    amplitude_scale: Option<Spanned<f64>>,
}

/// `[depth]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDepth {
    x: Option<Spanned<Vec<Spanned<f64>>>>,
    s: Option<Spanned<Vec<Spanned<f64>>>>,
    added_mass_coefficient: Option<Spanned<f64>>,
}

/// `[hydraulics]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHydraulics {
    system_pressure: Option<Spanned<f64>>,
    valve_gain: Option<Spanned<f64>>,
    valve_reference_pressure: Option<Spanned<f64>>,
    valve_max_current: Option<Spanned<f64>>,
    cylinders: Option<Spanned<Vec<Spanned<RawCylinder>>>>,
}

/// `[actuators]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawActuators {
    torque_limit: Option<Spanned<Vec<Spanned<f64>>>>,
    bandwidth_hz: Option<Spanned<Vec<Spanned<f64>>>>,
    velocity_limit: Option<Spanned<Vec<Spanned<f64>>>>,
}

/// One `[[hydraulics.cylinders]]` entry.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCylinder {
    proximal: Option<Spanned<Vec<Spanned<f64>>>>,
    distal: Option<Spanned<Vec<Spanned<f64>>>>,
    bore: Option<Spanned<f64>>,
    rod: Option<Spanned<f64>>,
    orientation: Option<Spanned<String>>,
}

// ---------------------------------------------------------------------------------------
// Units.

/// A unit of the file: its symbol (for messages) and its size in SI.
#[derive(Clone, Debug)]
struct Unit {
    symbol: String,
    to_si: f64,
}

impl Unit {
    /// A unit with no dimension (factor 1, empty symbol).
    fn dimensionless() -> Unit {
        Unit::fixed("", 1.0)
    }

    /// A unit the file cannot change (e.g. Hz, kg/m³).
    fn fixed(symbol: &str, to_si: f64) -> Unit {
        Unit {
            symbol: symbol.to_owned(),
            to_si,
        }
    }
}

/// The accepted spellings of one `[units]` key and their SI factors, SI first.
struct UnitChoices {
    key: &'static str,
    names: &'static [&'static str],
    factors: &'static [f64],
}

const MASS_UNITS: UnitChoices = UnitChoices {
    key: "mass",
    names: &["kg", "lbm"],
    factors: &[1.0, units::LBM],
};
const LENGTH_UNITS: UnitChoices = UnitChoices {
    key: "length",
    names: &["m", "in"],
    factors: &[1.0, units::INCH],
};
const INERTIA_UNITS: UnitChoices = UnitChoices {
    key: "inertia",
    names: &["kg*m^2", "lbm*in^2"],
    factors: &[1.0, units::LBM_IN2],
};
const ANGLE_UNITS: UnitChoices = UnitChoices {
    key: "angle",
    names: &["rad", "deg"],
    factors: &[1.0, units::DEGREE],
};
const PRESSURE_UNITS: UnitChoices = UnitChoices {
    key: "pressure",
    names: &["Pa", "psi"],
    factors: &[1.0, units::PSI],
};
const FLOW_UNITS: UnitChoices = UnitChoices {
    key: "flow",
    names: &["m^3/s", "gpm"],
    factors: &[1.0, units::GPM],
};
const CURRENT_UNITS: UnitChoices = UnitChoices {
    key: "current",
    names: &["A", "mA"],
    factors: &[1.0, units::MILLIAMPERE],
};
const TORQUE_UNITS: UnitChoices = UnitChoices {
    key: "torque",
    names: &["N*m", "in*lbf"],
    factors: &[1.0, units::IN_LBF],
};

/// The units the file declared, one per kind of quantity.
struct FileUnits {
    mass: Unit,
    length: Unit,
    inertia: Unit,
    angle: Unit,
    pressure: Unit,
    flow: Unit,
    current: Unit,
    torque: Unit,
}

impl FileUnits {
    /// The file's angle unit per second (rad/s or deg/s).
    fn angle_rate(&self) -> Unit {
        Unit {
            symbol: format!("{}/s", self.angle.symbol),
            to_si: self.angle.to_si,
        }
    }
}

/// The accepted `orientation` spellings, in the order of [`ORIENTATIONS`].
const ORIENTATION_NAMES: &[&str] = &["bore-proximal", "rod-proximal"];
/// The orientations named by [`ORIENTATION_NAMES`].
const ORIENTATIONS: [Orientation; 2] = [Orientation::BoreProximal, Orientation::RodProximal];

// ---------------------------------------------------------------------------------------
// The reader.

/// Validates one document and converts it to SI; knows the text, to turn spans into lines.
struct Reader<'a> {
    text: &'a str,
    source_name: &'a str,
    defaults: Defaults,
    /// The VCUUV, parsed on first need for the values of absent tables.
    fallback: OnceCell<Vehicle>,
}

/// A byte span in the text, if known.
type Span = Option<Range<usize>>;

impl<'a> Reader<'a> {
    fn new(text: &'a str, source_name: &'a str, defaults: Defaults) -> Reader<'a> {
        Reader {
            text,
            source_name,
            defaults,
            fallback: OnceCell::new(),
        }
    }

    /// An error at `span` (for its line) about `field`.
    fn error(&self, span: Span, field: impl Into<String>, problem: Problem) -> GeometryError {
        GeometryError {
            source_name: self.source_name.to_owned(),
            line: span.map(|s| line_of(self.text, s.start)),
            field: field.into(),
            problem,
        }
    }

    /// Parses and validates the whole document.
    fn vehicle(&self) -> Result<Vehicle, GeometryError> {
        let raw = self.raw_file()?;
        let units = self.units(raw.units.as_ref())?;
        let name = self.name(raw.name.as_ref())?;
        let rho = match &raw.water {
            Some(water) => {
                let rho = self.required(&water.get_ref().rho, Some(water.span()), "water.rho")?;
                self.positive(rho, "water.rho", &Unit::fixed("kg/m^3", 1.0))?
            }
            None => self.default_of("water", |v| v.rho)?,
        };
        let links_raw = self.required(&raw.links, None, "links")?;
        let links = self.links(links_raw, &units)?;
        let added_mass = self.added_mass(links_raw, &units)?;
        let gait = match &raw.gait {
            Some(gait) => self.gait(gait, &units)?,
            // The VCUUV's gait scaled to this chain: Table 2.1 is in body lengths.
            None => self.default_of("gait", |v| {
                let tail: f64 = links.iter().map(|l| l.length).sum();
                let vcuuv_tail: f64 = v.links.iter().map(|l| l.length).sum();
                v.gait.scaled(tail / vcuuv_tail)
            })?,
        };
        // Distance from joint 1 to the tail tip, in the file's length unit and in SI.
        let tip_file: f64 = links_raw.get_ref().iter().map(raw_length).sum();
        let tip = tip_file * units.length.to_si;
        let depth = match &raw.depth {
            Some(depth) => self.depth(depth, &units.length, tip_file)?,
            None => {
                let depth = self.default_of("depth", |v| v.depth.clone())?;
                let covered = depth.x.last().copied().unwrap_or(0.0);
                if covered < tip * (1.0 - TIP_COVERAGE_RTOL) {
                    return Err(self.error(
                        None,
                        "depth",
                        Problem::DefaultDepthTooShort {
                            covered: covered / units.length.to_si,
                            tip: tip_file,
                            unit: units.length.symbol.clone(),
                        },
                    ));
                }
                depth
            }
        };
        // The added-mass coefficient goes with the depth it multiplies: the file's (1, strip
        // theory, when its [depth] omits it), or the default vehicle's with its profile.
        let added_mass_coefficient = match &raw.depth {
            Some(d) => match &d.get_ref().added_mass_coefficient {
                Some(v) => {
                    self.positive(v, "depth.added_mass_coefficient", &Unit::dimensionless())?
                }
                None => 1.0,
            },
            None => self.default_of("depth", |v| v.added_mass_coefficient)?,
        };
        let hydraulics = match &raw.hydraulics {
            Some(h) => Some(self.hydraulics(h, &units, links.len())?),
            None => None,
        };
        let actuators = match &raw.actuators {
            Some(a) => Some(self.actuators(a, &units, links.len(), hydraulics.is_some())?),
            None => None,
        };
        // The nose's distance forward of joint 1 in the file's length unit, as written (the
        // default profile's in SI, converted).
        let nose = match raw.depth.as_ref().and_then(|d| d.get_ref().x.as_ref()) {
            Some(x) => -x.get_ref().first().map_or(0.0, |v| *v.get_ref()),
            None => -depth.x[0] / units.length.to_si,
        };
        let forebody = match &raw.forebody {
            Some(f) => Some(self.forebody(f, &units, nose)?),
            None => None,
        };
        let drag = match &raw.drag {
            Some(d) => Some(self.drag(d, &units)?),
            None => None,
        };
        let environment = self.environment(raw.environment.as_ref(), links_raw, &links, &units)?;
        let length_placeholder = links_raw
            .get_ref()
            .iter()
            .position(|t| t.get_ref().length_placeholder == Some(true));
        Ok(Vehicle {
            name,
            links,
            rho,
            gait,
            depth,
            added_mass_coefficient,
            hydraulics,
            actuators,
            added_mass,
            forebody,
            drag,
            environment,
            length_placeholder,
        })
    }

    /// `[environment] gravity` and the links' joint and buoyancy terms (`joint_damping`,
    /// `joint_friction`, `armature`, `displaced_volume`, `buoyancy_centroid`; each ≥ 0 but
    /// the centre of buoyancy, which defaults to the link's centroid). The terms are kept
    /// only when some link has one.
    fn environment(
        &self,
        table: Option<&Spanned<RawEnvironment>>,
        raw: &Spanned<Vec<Spanned<RawLink>>>,
        links: &[Link],
        units: &FileUnits,
    ) -> Result<Environment, GeometryError> {
        let (l, t) = (&units.length, &units.torque);
        let gravity = match table.and_then(|e| e.get_ref().gravity.as_ref()) {
            Some(g) => {
                let unit = Unit {
                    symbol: format!("{}/s^2", l.symbol),
                    to_si: l.to_si,
                };
                self.pair(g, "environment.gravity", &unit)?
            }
            None => [0.0; 2],
        };
        let damping_unit = Unit {
            symbol: format!("{}*s/rad", t.symbol),
            to_si: t.to_si,
        };
        let volume_unit = Unit {
            symbol: format!("{}^3", l.symbol),
            to_si: l.to_si.powi(3),
        };
        let mut terms = Vec::with_capacity(links.len());
        for (i, (table, link)) in raw.get_ref().iter().zip(links).enumerate() {
            let r = table.get_ref();
            let field = |key: &str| format!("links[{i}].{key}");
            let opt = |v: &Option<Spanned<f64>>, key: &str, unit: &Unit| match v {
                Some(v) => self.non_negative(v, &field(key), unit),
                None => Ok(0.0),
            };
            let buoyancy_centroid = match &r.buoyancy_centroid {
                Some(c) => self.pair(c, &field("buoyancy_centroid"), l)?,
                None => [link.centroid, link.lateral_centroid],
            };
            terms.push(LinkTerms {
                damping: opt(&r.joint_damping, "joint_damping", &damping_unit)?,
                friction: opt(&r.joint_friction, "joint_friction", t)?,
                armature: opt(&r.armature, "armature", &units.inertia)?,
                displaced_volume: opt(&r.displaced_volume, "displaced_volume", &volume_unit)?,
                buoyancy_centroid,
            });
        }
        if terms.iter().all(LinkTerms::is_zero) {
            terms.clear();
        }
        Ok(Environment {
            gravity,
            links: terms,
        })
    }

    /// A pair `[x, y]` of finite numbers, converted to SI with `unit`.
    fn pair(
        &self,
        raw: &Spanned<Vec<Spanned<f64>>>,
        field: &str,
        unit: &Unit,
    ) -> Result<[f64; 2], GeometryError> {
        let values = raw.get_ref();
        if values.len() != 2 {
            return Err(self.error(Some(raw.span()), field, Problem::NotAPoint(values.len())));
        }
        Ok([
            self.finite(&values[0], &format!("{field}[0]"), unit)?,
            self.finite(&values[1], &format!("{field}[1]"), unit)?,
        ])
    }

    /// Deserializes the text into the raw structs, turning TOML and serde errors into
    /// located [`GeometryError`]s.
    fn raw_file(&self) -> Result<RawFile, GeometryError> {
        let doc = DeTable::parse(self.text)
            .map_err(|e| self.error(e.span(), "", Problem::Syntax(e.message().to_owned())))?;
        RawFile::deserialize(toml::de::Deserializer::from(doc.clone())).map_err(|e| {
            let field = e
                .span()
                .map(|span| field_at(doc.get_ref(), span.start))
                .unwrap_or_default();
            self.error(e.span(), field, Problem::Schema(e.message().to_owned()))
        })
    }

    /// The value of a required key, or a [`Problem::Missing`] error located at the line of
    /// the enclosing table (`parent`: its span, `None` at top level).
    fn required<'v, T>(
        &self,
        value: &'v Option<T>,
        parent: Span,
        field: &str,
    ) -> Result<&'v T, GeometryError> {
        value
            .as_ref()
            .ok_or_else(|| self.error(parent, field, Problem::Missing))
    }

    /// The VCUUV's value for an absent optional table, or an error if defaults are off.
    fn default_of<T>(
        &self,
        table: &str,
        pick: impl FnOnce(&Vehicle) -> T,
    ) -> Result<T, GeometryError> {
        match self.defaults {
            Defaults::Vcuuv => Ok(pick(self.fallback.get_or_init(Vehicle::vcuuv))),
            Defaults::Required => Err(self.error(None, table, Problem::Missing)),
        }
    }

    /// A finite number, converted to SI with `unit`.
    fn finite(&self, v: &Spanned<f64>, field: &str, unit: &Unit) -> Result<f64, GeometryError> {
        let x = *v.get_ref();
        if !x.is_finite() {
            return Err(self.error(Some(v.span()), field, Problem::NotFinite(x)));
        }
        self.representable(x * unit.to_si, v, field, unit)
    }

    /// `si`, the SI value derived from `v`, or an error if it overflowed to infinity.
    fn representable(
        &self,
        si: f64,
        v: &Spanned<f64>,
        field: &str,
        unit: &Unit,
    ) -> Result<f64, GeometryError> {
        if si.is_finite() {
            Ok(si)
        } else {
            Err(self.error(
                Some(v.span()),
                field,
                Problem::Overflow {
                    value: *v.get_ref(),
                    unit: unit.symbol.clone(),
                },
            ))
        }
    }

    /// A finite number > 0, converted to SI with `unit`.
    fn positive(&self, v: &Spanned<f64>, field: &str, unit: &Unit) -> Result<f64, GeometryError> {
        let si = self.finite(v, field, unit)?;
        if *v.get_ref() > 0.0 {
            Ok(si)
        } else {
            Err(self.error(
                Some(v.span()),
                field,
                Problem::NotPositive {
                    value: *v.get_ref(),
                    unit: unit.symbol.clone(),
                },
            ))
        }
    }

    /// A finite number ≥ 0, converted to SI with `unit`.
    fn non_negative(
        &self,
        v: &Spanned<f64>,
        field: &str,
        unit: &Unit,
    ) -> Result<f64, GeometryError> {
        let si = self.finite(v, field, unit)?;
        if *v.get_ref() >= 0.0 {
            Ok(si)
        } else {
            Err(self.error(
                Some(v.span()),
                field,
                Problem::Negative {
                    value: *v.get_ref(),
                    unit: unit.symbol.clone(),
                },
            ))
        }
    }

    /// `name`: a non-empty string.
    fn name(&self, name: Option<&Spanned<String>>) -> Result<String, GeometryError> {
        let name = self.required(&name, None, "name")?;
        if name.get_ref().trim().is_empty() {
            return Err(self.error(Some(name.span()), "name", Problem::Empty));
        }
        Ok(name.get_ref().clone())
    }

    /// `[units]`: each key one of its accepted spellings, SI when absent.
    fn units(&self, raw: Option<&Spanned<RawUnits>>) -> Result<FileUnits, GeometryError> {
        let pick = |value: Option<&Spanned<String>>, choices: &UnitChoices| match value {
            None => Ok(Unit::fixed(choices.names[0], choices.factors[0])),
            Some(value) => {
                let index = self.choice(value, &format!("units.{}", choices.key), choices.names)?;
                Ok(Unit::fixed(choices.names[index], choices.factors[index]))
            }
        };
        let u = raw.map(Spanned::get_ref);
        Ok(FileUnits {
            mass: pick(u.and_then(|u| u.mass.as_ref()), &MASS_UNITS)?,
            length: pick(u.and_then(|u| u.length.as_ref()), &LENGTH_UNITS)?,
            inertia: pick(u.and_then(|u| u.inertia.as_ref()), &INERTIA_UNITS)?,
            angle: pick(u.and_then(|u| u.angle.as_ref()), &ANGLE_UNITS)?,
            pressure: pick(u.and_then(|u| u.pressure.as_ref()), &PRESSURE_UNITS)?,
            flow: pick(u.and_then(|u| u.flow.as_ref()), &FLOW_UNITS)?,
            current: pick(u.and_then(|u| u.current.as_ref()), &CURRENT_UNITS)?,
            torque: pick(u.and_then(|u| u.torque.as_ref()), &TORQUE_UNITS)?,
        })
    }

    /// The index of `value` among `names`, or an [`Problem::UnknownName`] error.
    fn choice(
        &self,
        value: &Spanned<String>,
        field: &str,
        names: &'static [&'static str],
    ) -> Result<usize, GeometryError> {
        names
            .iter()
            .position(|n| *n == value.get_ref().as_str())
            .ok_or_else(|| {
                self.error(
                    Some(value.span()),
                    field,
                    Problem::UnknownName {
                        got: value.get_ref().clone(),
                        expected: names,
                    },
                )
            })
    }

    /// `[[links]]`: at least one, each with positive mass, inertia and length and a finite
    /// centroid (along and, optionally, across the link).
    fn links(
        &self,
        raw: &Spanned<Vec<Spanned<RawLink>>>,
        units: &FileUnits,
    ) -> Result<Vec<Link>, GeometryError> {
        if raw.get_ref().is_empty() {
            return Err(self.error(Some(raw.span()), "links", Problem::NoLinks));
        }
        raw.get_ref()
            .iter()
            .enumerate()
            .map(|(i, table)| {
                let path = format!("links[{i}]");
                let link = table.get_ref();
                let field = |key: &str| format!("{path}.{key}");
                let mass_raw = self.required(&link.mass, Some(table.span()), &field("mass"))?;
                let mass = self.positive(mass_raw, &field("mass"), &units.mass)?;
                let inertia_raw =
                    self.required(&link.inertia, Some(table.span()), &field("inertia"))?;
                let inertia = self.positive(inertia_raw, &field("inertia"), &units.inertia)?;
                let length_raw =
                    self.required(&link.length, Some(table.span()), &field("length"))?;
                let length = self.positive(length_raw, &field("length"), &units.length)?;
                let centroid_raw =
                    self.required(&link.centroid, Some(table.span()), &field("centroid"))?;
                let centroid = self.finite(centroid_raw, &field("centroid"), &units.length)?;
                let lateral_centroid = match &link.lateral_centroid {
                    Some(v) => self.finite(v, &field("lateral_centroid"), &units.length)?,
                    None => 0.0,
                };
                Ok(Link {
                    mass,
                    inertia,
                    length,
                    centroid,
                    lateral_centroid,
                })
            })
            .collect()
    }

    /// The links' `added_mass = [M0, M1, M2, m_a(0), m_a(l)]` (file mass and length
    /// units: M, M·L, M·L², M/L, M/L; each ≥ 0): on every link or on none.
    fn added_mass(
        &self,
        raw: &Spanned<Vec<Spanned<RawLink>>>,
        units: &FileUnits,
    ) -> Result<Option<Vec<Moments>>, GeometryError> {
        let tables = raw.get_ref();
        let given = tables
            .iter()
            .filter(|t| t.get_ref().added_mass.is_some())
            .count();
        if given == 0 {
            return Ok(None);
        }
        let (m, l) = (&units.mass, &units.length);
        let unit = |suffix: &str, power: i32| Unit {
            symbol: format!("{}{suffix}", m.symbol),
            to_si: m.to_si * l.to_si.powi(power),
        };
        let kinds = [
            unit("", 0),
            unit(&format!("*{}", l.symbol), 1),
            unit(&format!("*{}^2", l.symbol), 2),
            unit(&format!("/{}", l.symbol), -1),
            unit(&format!("/{}", l.symbol), -1),
        ];
        tables
            .iter()
            .enumerate()
            .map(|(i, table)| {
                let field = format!("links[{i}].added_mass");
                let values = match &table.get_ref().added_mass {
                    Some(v) => v,
                    None => {
                        return Err(self.error(Some(table.span()), field, Problem::Missing));
                    }
                };
                if values.get_ref().len() != 5 {
                    return Err(self.error(
                        Some(values.span()),
                        field,
                        Problem::AddedMassCount(values.get_ref().len()),
                    ));
                }
                let mut out = [0.0; 5];
                for (k, v) in values.get_ref().iter().enumerate() {
                    out[k] = self.non_negative(v, &format!("{field}[{k}]"), &kinds[k])?;
                }
                Ok(Moments::from_array(out))
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }

    /// `[gait]`.
    fn gait(&self, table: &Spanned<RawGait>, units: &FileUnits) -> Result<Gait, GeometryError> {
        let g = table.get_ref();
        let req = |v: &Option<Spanned<f64>>, key: &str| {
            self.required(v, Some(table.span()), &format!("gait.{key}"))
                .cloned()
                .map(|v| (v, format!("gait.{key}")))
        };
        let per_length = Unit {
            symbol: format!("1/{}", units.length.symbol),
            to_si: 1.0 / units.length.to_si,
        };
        let (v, f) = req(&g.frequency_hz, "frequency_hz")?;
        let frequency = self.positive(&v, &f, &Unit::fixed("Hz", 1.0))?;
        let (speed_raw, speed_field) =
            req(&g.speed_body_lengths_per_s, "speed_body_lengths_per_s")?;
        let speed_unit = Unit::fixed("body lengths/s", 1.0);
        let speed_bl = self.non_negative(&speed_raw, &speed_field, &speed_unit)?;
        let (v, f) = req(&g.c1, "c1")?;
        let c1 = self.finite(&v, &f, &Unit::dimensionless())?;
        let (v, f) = req(&g.c2, "c2")?;
        let c2 = self.finite(&v, &f, &per_length)?;
        let (v, f) = req(&g.wavelength, "wavelength")?;
        let wavelength = self.positive(&v, &f, &units.length)?;
        let (v, f) = req(&g.body_length, "body_length")?;
        let body_length = self.positive(&v, &f, &units.length)?;
        let (v, f) = req(&g.theta0, "theta0")?;
        let theta0 = self.finite(&v, &f, &units.angle)?;
        let (v, f) = req(&g.psi, "psi")?;
        let psi = self.finite(&v, &f, &units.angle)?;
        // Optional: absent, the envelope starts at joint 1 with Table 2.1's coefficients as
        // printed (docs/model.md §14.2).
        let envelope_origin = match &g.envelope_origin {
            Some(v) => self.non_negative(v, "gait.envelope_origin", &units.length)?,
            None => 0.0,
        };
        let amplitude_scale = match &g.amplitude_scale {
            Some(v) => self.positive(v, "gait.amplitude_scale", &Unit::dimensionless())?,
            None => 1.0,
        };
        let speed = self.representable(
            speed_bl * body_length,
            &speed_raw,
            &speed_field,
            &speed_unit,
        )?;
        Ok(Gait {
            frequency,
            speed,
            c1,
            c2,
            wavelength,
            body_length,
            theta0,
            psi,
            envelope_origin,
            amplitude_scale,
        })
    }

    /// `[depth]`: paired, strictly increasing knots covering `[0, tip]` (file units), depths ≥ 0.
    fn depth(
        &self,
        table: &Spanned<RawDepth>,
        length: &Unit,
        tip: f64,
    ) -> Result<DepthProfile, GeometryError> {
        let d = table.get_ref();
        let x_raw = self.required(&d.x, Some(table.span()), "depth.x")?;
        let s_raw = self.required(&d.s, Some(table.span()), "depth.s")?;
        let (xs, ss) = (x_raw.get_ref(), s_raw.get_ref());
        if xs.len() != ss.len() {
            return Err(self.error(
                Some(s_raw.span()),
                "depth.s",
                Problem::DepthLengthMismatch {
                    x: xs.len(),
                    s: ss.len(),
                },
            ));
        }
        if xs.len() < 2 {
            return Err(self.error(
                Some(x_raw.span()),
                "depth.x",
                Problem::TooFewKnots(xs.len()),
            ));
        }
        let mut x = Vec::with_capacity(xs.len());
        let mut s = Vec::with_capacity(ss.len());
        for (i, (xi, si)) in xs.iter().zip(ss).enumerate() {
            let x_field = format!("depth.x[{i}]");
            x.push(self.finite(xi, &x_field, length)?);
            s.push(self.non_negative(si, &format!("depth.s[{i}]"), length)?);
            if i > 0 && xi.get_ref() <= xs[i - 1].get_ref() {
                return Err(self.error(
                    Some(xi.span()),
                    x_field,
                    Problem::NotIncreasing {
                        previous: *xs[i - 1].get_ref(),
                        value: *xi.get_ref(),
                        unit: length.symbol.clone(),
                    },
                ));
            }
        }
        let (first, last) = (&xs[0], &xs[xs.len() - 1]);
        if *first.get_ref() > 0.0 {
            return Err(self.error(
                Some(first.span()),
                "depth.x[0]",
                Problem::DepthStartsAft {
                    value: *first.get_ref(),
                    unit: length.symbol.clone(),
                },
            ));
        }
        if *last.get_ref() < tip * (1.0 - TIP_COVERAGE_RTOL) {
            return Err(self.error(
                Some(last.span()),
                format!("depth.x[{}]", xs.len() - 1),
                Problem::DepthEndsShort {
                    value: *last.get_ref(),
                    tip,
                    unit: length.symbol.clone(),
                },
            ));
        }
        Ok(DepthProfile { x, s })
    }

    /// `[forebody]`: positive mass and inertia, the centroid between joint 1 and the nose; the
    /// depth table (already validated) must reach forward of joint 1 to the nose, `nose` (in
    /// the file's length unit) forward of it.
    fn forebody(
        &self,
        table: &Spanned<RawForebody>,
        units: &FileUnits,
        nose: f64,
    ) -> Result<Forebody, GeometryError> {
        let f = table.get_ref();
        let req = |v: &Option<Spanned<f64>>, key: &str| {
            self.required(v, Some(table.span()), &format!("forebody.{key}"))
                .cloned()
                .map(|v| (v, format!("forebody.{key}")))
        };
        let (v, field) = req(&f.mass, "mass")?;
        let mass = self.positive(&v, &field, &units.mass)?;
        let (v, field) = req(&f.inertia, "inertia")?;
        let inertia = self.positive(&v, &field, &units.inertia)?;
        let (centroid_raw, centroid_field) = req(&f.centroid, "centroid")?;
        let centroid = self.non_negative(&centroid_raw, &centroid_field, &units.length)?;
        if nose <= 0.0 {
            return Err(self.error(
                Some(table.span()),
                "forebody",
                Problem::NoNose {
                    first: -nose,
                    unit: units.length.symbol.clone(),
                },
            ));
        }
        if *centroid_raw.get_ref() > nose {
            return Err(self.error(
                Some(centroid_raw.span()),
                centroid_field,
                Problem::CentroidOutsideForebody {
                    value: *centroid_raw.get_ref(),
                    nose,
                    unit: units.length.symbol.clone(),
                },
            ));
        }
        Ok(Forebody {
            mass,
            inertia,
            centroid,
        })
    }

    /// `[drag]`: coefficients ≥ 0 (dimensionless), a positive wetted area in the length unit
    /// squared.
    fn drag(&self, table: &Spanned<RawDrag>, units: &FileUnits) -> Result<Drag, GeometryError> {
        let d = table.get_ref();
        let req = |v: &Option<Spanned<f64>>, key: &str| {
            self.required(v, Some(table.span()), &format!("drag.{key}"))
                .cloned()
                .map(|v| (v, format!("drag.{key}")))
        };
        let area = Unit {
            symbol: format!("{}^2", units.length.symbol),
            to_si: units.length.to_si * units.length.to_si,
        };
        let (v, field) = req(&d.axial_coefficient, "axial_coefficient")?;
        let axial_coefficient = self.non_negative(&v, &field, &Unit::dimensionless())?;
        let (v, field) = req(&d.wetted_area, "wetted_area")?;
        let wetted_area = self.positive(&v, &field, &area)?;
        let (v, field) = req(&d.crossflow_coefficient, "crossflow_coefficient")?;
        let crossflow_coefficient = self.non_negative(&v, &field, &Unit::dimensionless())?;
        Ok(Drag {
            axial_coefficient,
            wetted_area,
            crossflow_coefficient,
        })
    }

    /// `[hydraulics]`: positive pressures, gain and current, one valid cylinder per link.
    fn hydraulics(
        &self,
        table: &Spanned<RawHydraulics>,
        units: &FileUnits,
        links: usize,
    ) -> Result<Hydraulics, GeometryError> {
        let h = table.get_ref();
        let gain_unit = Unit {
            symbol: format!("{}/{}", units.flow.symbol, units.current.symbol),
            to_si: units.flow.to_si / units.current.to_si,
        };
        let scalar = |v: &Option<Spanned<f64>>, key: &str, unit: &Unit| {
            let field = format!("hydraulics.{key}");
            let v = self.required(v, Some(table.span()), &field)?;
            self.positive(v, &field, unit)
        };
        let system_pressure = scalar(&h.system_pressure, "system_pressure", &units.pressure)?;
        let valve_gain = scalar(&h.valve_gain, "valve_gain", &gain_unit)?;
        let valve_reference_pressure = scalar(
            &h.valve_reference_pressure,
            "valve_reference_pressure",
            &units.pressure,
        )?;
        let valve_max_current = scalar(&h.valve_max_current, "valve_max_current", &units.current)?;
        let cylinders_raw =
            self.required(&h.cylinders, Some(table.span()), "hydraulics.cylinders")?;
        let cylinders = cylinders_raw
            .get_ref()
            .iter()
            .enumerate()
            .map(|(i, c)| self.cylinder(c, &format!("hydraulics.cylinders[{i}]"), units))
            .collect::<Result<Vec<_>, _>>()?;
        if cylinders.len() != links {
            return Err(self.error(
                Some(cylinders_raw.span()),
                "hydraulics.cylinders",
                Problem::CylinderCount {
                    cylinders: cylinders.len(),
                    links,
                },
            ));
        }
        Ok(Hydraulics {
            cylinders,
            system_pressure,
            valve_gain,
            valve_reference_pressure,
            valve_max_current,
        })
    }

    /// `[actuators]`: one positive torque limit per link (required unless the file has
    /// `[hydraulics]`, whose cylinders then give the limits) and optionally one positive
    /// bandwidth per link, Hz.
    fn actuators(
        &self,
        table: &Spanned<RawActuators>,
        units: &FileUnits,
        links: usize,
        has_hydraulics: bool,
    ) -> Result<Actuators, GeometryError> {
        let a = table.get_ref();
        let per_joint = |raw: &Spanned<Vec<Spanned<f64>>>, key: &str, unit: &Unit| {
            let field = format!("actuators.{key}");
            let values = raw.get_ref();
            if values.len() != links {
                return Err(self.error(
                    Some(raw.span()),
                    field,
                    Problem::ActuatorCount {
                        values: values.len(),
                        links,
                    },
                ));
            }
            values
                .iter()
                .enumerate()
                .map(|(i, v)| self.positive(v, &format!("{field}[{i}]"), unit))
                .collect::<Result<Vec<_>, _>>()
        };
        let torque_limit = match (&a.torque_limit, has_hydraulics) {
            (Some(raw), _) => Some(per_joint(raw, "torque_limit", &units.torque)?),
            (None, true) => None,
            (None, false) => {
                return Err(self.error(
                    Some(table.span()),
                    "actuators.torque_limit",
                    Problem::TorqueLimitMissing,
                ));
            }
        };
        let bandwidth = match &a.bandwidth_hz {
            Some(raw) => Some(per_joint(raw, "bandwidth_hz", &Unit::fixed("Hz", 1.0))?),
            None => None,
        };
        let velocity_limit = match &a.velocity_limit {
            Some(raw) => Some(per_joint(raw, "velocity_limit", &units.angle_rate())?),
            None => None,
        };
        Ok(Actuators {
            torque_limit,
            bandwidth,
            velocity_limit,
        })
    }

    /// One `[[hydraulics.cylinders]]` entry at `path`.
    fn cylinder(
        &self,
        table: &Spanned<RawCylinder>,
        path: &str,
        units: &FileUnits,
    ) -> Result<Cylinder, GeometryError> {
        let c = table.get_ref();
        let field = |key: &str| format!("{path}.{key}");
        let point = |v: &Option<Spanned<Vec<Spanned<f64>>>>, key: &str| {
            let p = self.required(v, Some(table.span()), &field(key))?;
            let [x, y] = p.get_ref().as_slice() else {
                return Err(self.error(
                    Some(p.span()),
                    field(key),
                    Problem::NotAPoint(p.get_ref().len()),
                ));
            };
            Ok(Attachment {
                x: self.finite(x, &format!("{}[0]", field(key)), &units.length)?,
                y: self.finite(y, &format!("{}[1]", field(key)), &units.length)?,
            })
        };
        let proximal = point(&c.proximal, "proximal")?;
        let distal = point(&c.distal, "distal")?;
        let bore_raw = self.required(&c.bore, Some(table.span()), &field("bore"))?;
        let bore = self.positive(bore_raw, &field("bore"), &units.length)?;
        let rod_raw = self.required(&c.rod, Some(table.span()), &field("rod"))?;
        let rod = self.non_negative(rod_raw, &field("rod"), &units.length)?;
        if rod_raw.get_ref() >= bore_raw.get_ref() {
            return Err(self.error(
                Some(rod_raw.span()),
                field("rod"),
                Problem::RodNotThinnerThanBore {
                    rod: *rod_raw.get_ref(),
                    bore: *bore_raw.get_ref(),
                    unit: units.length.symbol.clone(),
                },
            ));
        }
        let orientation_raw =
            self.required(&c.orientation, Some(table.span()), &field("orientation"))?;
        let orientation =
            ORIENTATIONS[self.choice(orientation_raw, &field("orientation"), ORIENTATION_NAMES)?];
        Ok(Cylinder {
            proximal,
            distal,
            bore,
            rod,
            orientation,
        })
    }
}

/// A link's length as written (0 if absent: validation reports that before it matters).
fn raw_length(link: &Spanned<RawLink>) -> f64 {
    link.get_ref().length.as_ref().map_or(0.0, |l| *l.get_ref())
}

/// 1-based line of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    1 + text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
}

/// The path (`links[2].mass`) of the innermost key or value whose span contains `offset`;
/// empty if none does.
fn field_at(doc: &DeTable<'_>, offset: usize) -> String {
    let mut best: Option<(usize, String)> = None;
    visit_table(doc, "", offset, &mut best);
    best.map(|(_, path)| path).unwrap_or_default()
}

/// Records `path` as the best match if `span` contains `offset` and is no wider than the
/// best so far (ties go to the later, deeper candidate: a `[[links]]` header is the span
/// of both the array and its element).
fn consider(span: &Range<usize>, path: &str, offset: usize, best: &mut Option<(usize, String)>) {
    let contains = span.contains(&offset) || (span.is_empty() && span.start == offset);
    if contains && best.as_ref().is_none_or(|(width, _)| span.len() <= *width) {
        *best = Some((span.len(), path.to_owned()));
    }
}

fn visit_table(
    table: &DeTable<'_>,
    prefix: &str,
    offset: usize,
    best: &mut Option<(usize, String)>,
) {
    for (key, value) in table.iter() {
        let path = if prefix.is_empty() {
            key.get_ref().to_string()
        } else {
            format!("{prefix}.{}", key.get_ref())
        };
        consider(&key.span(), &path, offset, best);
        consider(&value.span(), &path, offset, best);
        visit_value(value.get_ref(), &path, offset, best);
    }
}

fn visit_value(value: &DeValue<'_>, path: &str, offset: usize, best: &mut Option<(usize, String)>) {
    match value {
        DeValue::Table(table) => visit_table(table, path, offset, best),
        DeValue::Array(array) => {
            for (i, element) in array.iter().enumerate() {
                let element_path = format!("{path}[{i}]");
                consider(&element.span(), &element_path, offset, best);
                visit_value(element.get_ref(), &element_path, offset, best);
            }
        }
        _ => {}
    }
}
