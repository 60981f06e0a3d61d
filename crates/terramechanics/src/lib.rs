//! roverdyn-terramechanics: wheel-soil interaction for planetary rovers.
//!
//! - `laws`: the constitutive soil laws (Mohr-Coulomb, Bekker, Reece, unloading-reloading,
//!   shear displacement, Janosi-Hanamoto, lateral shear, bulldozing, bearing capacity,
//!   grousers, slip-sinkage), one per file, pure functions in SI units.
//! - `bekker_wheel`, `exact_geometry`: Bekker's rigid wheel, closed form and exact arc.
//! - `wong_reece`: the Wong-Reece rigid wheel with lateral force, slip-sinkage, grousers,
//!   bulldozing and multi-pass memory; `testbed`: the steady-state single-wheel testbed.
//! - `models`: the per-wheel models used inside the dynamic simulation (`rigid`, `hybrid`,
//!   `wong-reece`), each a `Model` plus a mutable `State`.
//! - `soil`, `database`: validated soils and the cited soil database (`data/soils/*.toml`);
//!   `shear_strength`: published c-φ records without pressure-sinkage moduli (Mars regolith).

pub mod bekker_wheel;
pub mod database;
pub mod error;
pub mod exact_geometry;
pub mod gradeability;
pub mod laws;
pub mod models;
pub mod numeric;
pub mod shear_strength;
pub mod slip;
pub mod soil;
pub mod soil_memory;
pub mod testbed;
pub mod wong_reece;

pub use database::SoilDatabase;
pub use error::TerraError;
pub use shear_strength::ShearStrength;
pub use soil::{PressureSinkage, Soil, SoilSpec};
pub use soil_memory::SoilMemory;
pub use wong_reece::{Operating, WheelForces, WongReece, WongReeceWheel};
