//! placeholder
#![allow(missing_docs)]
pub mod body;
pub mod error;
pub mod integrator;
pub mod markers;
pub mod shape;
pub use body::{BodyKind, RigidBody2, RigidBody2Builder, StepReport, Trajectory};
pub use error::{Result, RigidBodyError};
pub use integrator::{History, Integrator, InternalFluid, InternalMomentumRate, LoadExtrapolation, StepScheme};
pub use markers::BodyMarkers;
pub use shape::{MassProperties, Shape2};
pub type Vec2 = nalgebra::Vector2<f64>;
pub type Pt2 = nalgebra::Point2<f64>;
pub type Iso2 = nalgebra::Isometry2<f64>;
