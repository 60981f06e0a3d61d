//! Slip-sinkage: a sinkage exponent that grows with slip.

/// Ding et al. (2011), *Experimental study and analysis on driving wheels' performance for
/// planetary exploration rovers moving in deformable soil*, J. Terramechanics 48(1):27-45:
/// the wheel's sinkage exponent is `N = n0 + n1 i`, fitted per soil and wheel, so that the
/// same load sinks deeper at higher slip. The skid branch `N = n0 + n2 |i|` mirrors it with a
/// separate coefficient (Ding et al. 2015, J. Field Robotics 32(6), use such a branch for
/// negative slip).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipSinkage {
    /// Growth of the exponent per unit driving slip, n1 [-].
    pub n1: f64,
    /// Growth of the exponent per unit skid, n2 [-].
    pub n2: f64,
}

impl SlipSinkage {
    /// The effective exponent at slip `i` for a soil of static exponent `n0`.
    pub fn exponent(&self, n0: f64, slip: f64) -> f64 {
        if slip >= 0.0 {
            n0 + self.n1 * slip
        } else {
            n0 + self.n2 * (-slip)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponent_is_static_at_zero_slip_and_linear() {
        let s = SlipSinkage { n1: 0.5, n2: 0.2 };
        assert_eq!(s.exponent(1.1, 0.0), 1.1);
        assert!((s.exponent(1.1, 0.4) - 1.3).abs() < 1e-15);
        assert!((s.exponent(1.1, -0.5) - 1.2).abs() < 1e-15);
    }
}
