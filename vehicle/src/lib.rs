//! # vehicle: rail vehicles riding on the structure
//!
//! Multibody vehicles in the vertical plane ([`planar`]), the CRH5 car of the seed
//! ([`presets`]), wheel–rail normal contact laws ([`contact`]), track irregularity
//! ([`irregularity`]) and trains that advance together with the structure through
//! their contacts ([`fleet`]); for the spatial wheelset, wheel and rail profiles
//! ([`profile`]) and their contact geometry ([`wheel_rail`]). Depends on fe-core only: the structure is seen through
//! the free rail displacement under each contact and its flexibility, supplied by the
//! caller each step.

pub mod axles;
pub mod comfort;
pub mod contact;
pub mod creep;
pub mod fleet;
pub mod irregularity;
pub mod lateral;
pub mod planar;
pub mod presets;
pub mod profile;
pub mod wheel_rail;

pub use contact::{hertz_constant, ContactLaw};
pub use fleet::{CouplingStats, Fleet, FleetError, Train};
pub use planar::{Body, Contact, PlanarVehicle, Suspension, VehicleError, GRAVITY};
