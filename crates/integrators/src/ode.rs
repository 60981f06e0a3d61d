//! The system interface every integrator drives: an ODE on a manifold times a vector space.

use nalgebra::DVector;

/// An ordinary differential equation whose state is a configuration `q` on a manifold plus a
/// Euclidean part `x`.
///
/// The configuration has `nq` coordinates (for example a unit quaternion has 4) and a tangent
/// space of dimension `nt` (3 for a rotation). Its rate is given as a tangent vector, and the
/// manifold is walked with [`ManifoldOde::retract`]. The Euclidean part `x` (size `nx`) holds the
/// joint rates `v` first and then any auxiliary states (integrated port energies, for example).
///
/// Integrators only ever combine tangent increments and call `retract`; they never add to `q`
/// directly, so the configuration stays on its manifold.
pub trait ManifoldOde {
    /// Number of configuration coordinates.
    fn nq(&self) -> usize;
    /// Dimension of the configuration's tangent space.
    fn nt(&self) -> usize;
    /// Number of Euclidean states.
    fn nx(&self) -> usize;

    /// Writes the time derivatives at `(t, q, x)`: the tangent rate of `q` into `dq` (size `nt`)
    /// and `dx/dt` into `dx` (size `nx`).
    fn rates(
        &mut self,
        t: f64,
        q: &DVector<f64>,
        x: &DVector<f64>,
        dq: &mut DVector<f64>,
        dx: &mut DVector<f64>,
    );

    /// Writes `q ⊕ dq` into `out`: the configuration reached from `q` by the tangent increment
    /// `dq` (for a rotation, `R · exp(dq)`).
    fn retract(&self, q: &DVector<f64>, dq: &DVector<f64>, out: &mut DVector<f64>);

    /// Writes `dexp⁻¹` of the retraction at `dq`, applied to the tangent vector `rate`.
    ///
    /// If `q(t) = q₀ ⊕ u(t)`, then `du/dt = dexp_inv(u, rate(q(t)))`. This is the correction the
    /// Runge–Kutta–Munthe-Kaas methods need to reach their full order on a Lie group
    /// (Munthe-Kaas 1998, BIT 38, eq. 2.5). The default is the identity, which is exact for a
    /// vector space.
    fn dexp_inv(&self, dq: &DVector<f64>, rate: &DVector<f64>, out: &mut DVector<f64>) {
        let _ = dq;
        out.copy_from(rate);
    }

    /// Writes the stiff diagonal of the Euclidean rates at `x`: for a state with a stiff
    /// self-term, `λᵢ = ∂ẋᵢ/∂xᵢ` into `lambda` (0 for the others), and for each state with
    /// `λᵢ ≠ 0` the weight `wᵢ` of its store, `Hᵢ = wᵢ xᵢ²/2` (for a winding's flux linkage
    /// `λ = −R/L`, `w = 1/L`), into `energy_weight`.
    ///
    /// The exponential integrator ([`crate::IntegratorKind::Etdrk4`]) reads it at the start of
    /// each step, splits `ẋ = Λ x + (ẋ − Λ x)` with it frozen over the step, takes the first part
    /// exactly, and books the energy its update removes from the stores as numerical
    /// dissipation; the other methods ignore it. The default has no stiff part.
    fn stiff_diagonal(
        &self,
        x: &DVector<f64>,
        lambda: &mut DVector<f64>,
        energy_weight: &mut DVector<f64>,
    ) {
        let _ = x;
        lambda.fill(0.0);
        energy_weight.fill(0.0);
    }

    /// Optional rates for the implicit-damping method ([`crate::IntegratorKind::ImplicitEuler`]):
    /// writes what [`ManifoldOde::rates`] writes, except that the joint accelerations (the first
    /// `nt` entries of `dx`) are `v̇ = (M + h·B)⁻¹ f(t, q, x)` instead of `M⁻¹ f`, where
    /// `B = −∂f/∂v` is the system's damping matrix (Coriolis derivatives dropped, as in MuJoCo's
    /// `implicitfast`), and returns `true`. A step of `v₊ = v + h·v̇` is then the linearly
    /// implicit (backward) Euler step of the damping forces.
    ///
    /// The default returns `false`: the system has no damping matrix, and the method falls back
    /// to [`ManifoldOde::rates`], which makes it the semi-implicit Euler method.
    fn rates_implicit(
        &mut self,
        t: f64,
        q: &DVector<f64>,
        x: &DVector<f64>,
        h: f64,
        dq: &mut DVector<f64>,
        dx: &mut DVector<f64>,
    ) -> bool {
        let _ = (t, q, x, h, dq, dx);
        false
    }

    /// `aᵀ B b` for the damping matrix `B` of the last [`ManifoldOde::rates_implicit`] call that
    /// returned `true` (`a`, `b` of length `nt`). The implicit method books with it the energy its
    /// update removes beyond what the rates booked. The default, for a system without a damping
    /// matrix, is 0.
    fn damping_form(&self, a: &[f64], b: &[f64]) -> f64 {
        let _ = (a, b);
        0.0
    }

    /// The stiff diagonal the implicit-damping method takes itself: that of
    /// [`ManifoldOde::stiff_diagonal`] without the states that [`ManifoldOde::rates_implicit`]
    /// already gives as the rates of their own linearly implicit update. The default is the
    /// whole stiff diagonal.
    fn implicit_stiff_diagonal(
        &self,
        x: &DVector<f64>,
        lambda: &mut DVector<f64>,
        energy_weight: &mut DVector<f64>,
    ) {
        self.stiff_diagonal(x, lambda, energy_weight);
    }

    /// The energy [J] that the linearly implicit updates inside the last
    /// [`ManifoldOde::rates_implicit`] call that returned `true` remove over a step beyond what
    /// the rates booked and beyond the damping matrix's share ([`ManifoldOde::damping_form`]);
    /// the implicit method adds it to the step's numerical dissipation. The default is 0.
    fn implicit_defect_j(&self) -> f64 {
        0.0
    }

    /// Optional fast path for the semi-implicit Euler method: writes only the tangent rate of `q`
    /// at `(t, q, x)` into `dq` and returns `true`.
    ///
    /// The default returns `false`, and the integrator then calls [`ManifoldOde::rates`] and
    /// discards `dx`. Implement it when the configuration rate is much cheaper than the dynamics
    /// (it usually is: `dq` depends on `x` alone).
    fn config_rate(
        &mut self,
        t: f64,
        q: &DVector<f64>,
        x: &DVector<f64>,
        dq: &mut DVector<f64>,
    ) -> bool {
        let _ = (t, q, x, dq);
        false
    }

    /// Writes, for each tangent coordinate at `q`, the magnitude the adaptive step control uses as
    /// the reference for the relative tolerance (`atol + rtol · magnitude`).
    ///
    /// The default is `|q_i|` when `nq == nt` (the configuration is a vector space, so tangent and
    /// configuration coordinates coincide) and `1` otherwise (for rotations: one radian).
    /// Override it for mixed configurations, such as a free joint's position and rotation.
    fn tangent_magnitude(&self, q: &DVector<f64>, out: &mut DVector<f64>) {
        if q.len() == out.len() {
            out.zip_apply(q, |o, qi| *o = qi.abs());
        } else {
            out.fill(1.0);
        }
    }
}
