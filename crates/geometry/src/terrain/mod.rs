//! Built-in analytic terrains, all height fields z = h(x, y) parametrised by u = x, v = y.

mod formula;
mod gaussian_hills;
mod plane;
mod sinusoid;

pub use formula::{FormulaTerrain, MAX_FORMULA_CHARS, MAX_FORMULA_NESTING};
pub use gaussian_hills::{GaussianHill, GaussianHills};
pub use plane::{InclinedPlane, Plane};
pub use sinusoid::Sinusoid;
