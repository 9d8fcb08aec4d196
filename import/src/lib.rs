#![doc = include_str!("../URDF.md")]
//!
//! ## The crate
//!
//! [`urdf::read_str`] and [`urdf::read_path`] parse a URDF and reduce it to a
//! [`PlanarChain`], refusing what the reduction cannot represent with an [`ImportError`];
//! [`PlanarChain::to_geometry_toml`] writes the chain as a geometry file.
//!
//! ```
//! let urdf = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <joint name="hinge" type="continuous">
//!     <parent link="base"/><child link="rod"/><axis xyz="0 0 1"/>
//!   </joint>
//!   <link name="rod">
//!     <inertial>
//!       <origin xyz="0.25 0 0"/><mass value="2"/>
//!       <inertia ixx="0" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.04"/>
//!     </inertial>
//!   </link>
//!   <joint name="rod_tip_joint" type="fixed">
//!     <origin xyz="0.5 0 0"/><parent link="rod"/><child link="rod_tip"/>
//!   </joint>
//!   <link name="rod_tip"/>
//! </robot>"#;
//! let chain = import::urdf::read_str(urdf, "pendulum.urdf", &Default::default())?;
//! let toml = chain.to_geometry_toml();
//! let vehicle = geometry::Vehicle::from_toml_str(&toml, "pendulum.toml").unwrap();
//! assert_eq!(vehicle.links[0].length, 0.5);
//! assert_eq!(vehicle.links[0].centroid, 0.25);
//! # Ok::<(), import::ImportError>(())
//! ```
#![warn(missing_docs)]

mod error;
mod geometry_file;
mod locate;
mod planar;
pub mod urdf;

pub use error::{Element, ImportError, Problem};
pub use planar::{JointKind, PlanarChain, PlanarLink, Tip};
