//! Glue between the physics crates (they do not depend on each other; all coupling lives here): grid views of the fluid, one-step borrowing adapters that
//! implement [`ibm_mls::LagrangianBody`] for membranes and rigid bodies, normal-probe loads, bond links and
//! contact forces. Nothing here is physics of its own; every formula lives in the crate it calls.

pub mod adhesion;
pub mod contact;
pub mod fluid;
pub mod grid;
pub mod kernel;
pub mod membrane;
pub mod rigid;
pub mod team;
