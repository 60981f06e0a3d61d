//! Grousers on a rigid wheel, by the effective-radius formulation.

/// Grousers modelled as in Ding et al. (2011), J. Terramechanics 48(1):27-45: the soil between
/// grousers is sheared at an effective radius `r_s = r + λ h` (0 ≤ λ ≤ 1 fitted; λ = 1 means the
/// soil shears at the grouser tips), which lengthens the shear displacement and so raises the
/// thrust, while the normal stress still acts on the rim radius `r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grousers {
    /// Grouser height h [m].
    pub height_m: f64,
    /// Fraction λ of the grouser height at which the soil shears [-].
    pub shear_height_fraction: f64,
}

impl Grousers {
    /// The radius at which the soil is sheared, `r + λ h`.
    pub fn shear_radius_m(&self, radius_m: f64) -> f64 {
        radius_m + self.shear_height_fraction * self.height_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tip_shearing_adds_the_full_height() {
        let g = Grousers {
            height_m: 0.01,
            shear_height_fraction: 1.0,
        };
        assert!((g.shear_radius_m(0.15) - 0.16).abs() < 1e-15);
    }
}
