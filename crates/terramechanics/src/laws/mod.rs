//! Constitutive soil laws as small pure functions in SI units, one law per file.
//!
//! Numbers in the equation tags refer to Appendix C of the seed report (Lamprianidis et al.),
//! which restates Bekker (1969) and Wong (2001, 2008).

pub mod bearing_capacity;
pub mod bekker_bulldozing;
pub mod bekker_pressure;
pub mod grousers;
pub mod hegedus_bulldozing;
pub mod janosi_hanamoto;
pub mod lateral;
pub mod mohr_coulomb;
pub mod reece_pressure;
pub mod shear_displacement;
pub mod slip_sinkage;
pub mod unload_reload;
