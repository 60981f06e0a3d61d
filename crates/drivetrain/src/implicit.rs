//! The linearly implicit step of a bond-graph component coupled to its joints, for the
//! implicit-damping integrator (`implicit-euler`).
//!
//! The graph's states `x` and the joint rates `q̇` at its ports evolve as
//! `ẋ = g(x, q̇)` and `M q̈ = f + τ(x, q̇)`. One linearly implicit Euler step of both together
//! (Hairer & Wanner 1996, *Solving ODEs II*, §IV.7), with `A = ∂g/∂x`, `G = ∂g/∂q̇`,
//! `Tₓ = ∂τ/∂x`, `T_u = ∂τ/∂q̇`, solves
//!
//! ```text
//! b = (I − hA)⁻¹ (g + h G q̈)                         the states' rates, x₊ = x + h b
//! (M + h B_mech + h B) q̈ = f + τ + Δτ                B = −T_u − h Tₓ (I − hA)⁻¹ G
//!                                                     Δτ = h Tₓ (I − hA)⁻¹ g
//! ```
//!
//! (the second line is the first substituted into the mechanism's rows: a Schur complement).
//! So the graph gives the mechanism a joint damper `B` and an effort `Δτ` beside its own `τ`,
//! and once the accelerations are known its states take the first line. For the gearbox's
//! shaft spring `k` with damper `c` this is `B = c + h k`: the torque of the spring at the end
//! of the step, as backward Euler has it; the winding's `−R/L`, the rotor's friction slope, the
//! back-EMF coupling and the speed controller's gains enter the same way, so a DC drive steps at
//! the mechanism's step and not at its own time constants.
//!
//! The Jacobian blocks are forward differences of the graph's own state equations, one
//! evaluation for the k-th state (or port) of every independent part at once
//! ([`roverdyn_bondgraph::Parts`]): `1 + max states + max ports per part` evaluations (6 for
//! a wheel drive). A W-method keeps its order whatever the matrix (Steihaug & Wolfbrandt 1979,
//! *Math. Comp.* 33), so the differences' error and two simplifications change only the
//! stability: within a part with several ports only `B`'s diagonal is folded into `M + h·B`
//! (a joint's dampers live on its diagonal), and a negative diagonal entry (a controller that
//! feeds power in) is dropped, as the contacts drop a damper's negative part, so that
//! `M + h·B` stays positive definite.
//!
//! Energy: the stages booked the explicit powers. The step's implicit terms remove, beyond the
//! damping matrix's share that the integrator books (`h² v̄ᵀ B q̈`), the work `−h v̄·Δτ` of the
//! extra effort at the step's mean joint rate and, in the stores, `H(x + h g) − H(x + h b)`:
//! their sum is the component's share of the run's numerical dissipation.

use crate::component::{JointLink, Scratch};
use nalgebra::DVector;
use roverdyn_bondgraph::{EvalError, Parts, System};

/// Forward-difference step for a state of magnitude `x`: relative 1e-7, absolute 1e-10. The
/// smallest scale in a rover drive is the rotor momentum over which the gearbox's tanh
/// friction turns (`J N v_s` = 2e-5 N·m·s for the RE 40 on 156:1 at 0.01 rad/s), five orders
/// above the step; round-off of rates of O(10) over 1e-10 is 1e-5 per unit, far below the
/// slopes (R/L = 3.6e3 /s).
fn state_step(x: f64) -> f64 {
    1e-7 * x.abs() + 1e-10
}

/// Forward-difference step for a joint rate `v` [rad/s]: below the friction's 0.01 rad/s by
/// seven orders.
fn rate_step(v: f64) -> f64 {
    1e-7 * v.abs() + 1e-9
}

/// One independent part: its states and ports, and its blocks of the linearisation.
#[derive(Debug, Clone)]
struct Part {
    /// Its states (indices into the carried states).
    states: Vec<usize>,
    /// Its ports (indices into the component's joint links).
    ports: Vec<usize>,
    /// `A` (n × n, row major), then `I − hA` and its LU factors in place.
    m: Vec<f64>,
    perm: Vec<usize>,
    /// `G` (n × p, row major), then `(I − hA)⁻¹ G`.
    z: Vec<f64>,
    /// `Tₓ` (p × n) and `T_u` (p × p), row major.
    tx: Vec<f64>,
    tu: Vec<f64>,
    /// `(I − hA)⁻¹ g`.
    y: Vec<f64>,
    /// Whether `I − hA` could be factored (else the part stays explicit this evaluation).
    implicit: bool,
}

impl Part {
    fn new(states: Vec<usize>, ports: Vec<usize>) -> Self {
        let (n, p) = (states.len(), ports.len());
        Part {
            states,
            ports,
            m: vec![0.0; n * n],
            perm: vec![0; n],
            z: vec![0.0; n * p],
            tx: vec![0.0; p * n],
            tu: vec![0.0; p * p],
            y: vec![0.0; n],
            implicit: false,
        }
    }
}

/// The linearisation of one component and the buffers of its implicit evaluations.
#[derive(Debug, Clone)]
pub(crate) struct Linearization {
    parts: Vec<Part>,
    max_states: usize,
    max_ports: usize,
    /// The state, rates and joint efforts of the unperturbed evaluation.
    x: Vec<f64>,
    g: Vec<f64>,
    tau: Vec<f64>,
    /// The extra effort `Δτ` and the joint damper `B` of each link.
    dtau: Vec<f64>,
    damper: Vec<f64>,
    /// Scratch for the stores' energies.
    tmp: Vec<f64>,
    /// The step of the evaluation prepared, until it is finished.
    prepared: Option<f64>,
}

impl Linearization {
    /// The parts of `system` (carrying `n_states` states) joined to `links`.
    pub(crate) fn new(system: &System, links: &[JointLink], n_states: usize) -> Self {
        let Parts {
            count,
            of_state,
            of_element,
        } = system.parts();
        let parts: Vec<Part> = (0..count)
            .map(|p| {
                let states = (0..n_states).filter(|&k| of_state[k] == p).collect();
                let ports = (0..links.len())
                    .filter(|&j| of_element[links[j].port.0] == p)
                    .collect();
                Part::new(states, ports)
            })
            .collect();
        Linearization {
            max_states: parts.iter().map(|p| p.states.len()).max().unwrap_or(0),
            max_ports: parts.iter().map(|p| p.ports.len()).max().unwrap_or(0),
            parts,
            x: vec![0.0; n_states],
            g: vec![0.0; n_states],
            tau: vec![0.0; links.len()],
            dtau: vec![0.0; links.len()],
            damper: vec![0.0; links.len()],
            tmp: vec![0.0; n_states],
            prepared: None,
        }
    }

    /// The extra effort `Δτ` and the joint damper `B` of link `j` in the prepared evaluation.
    pub(crate) fn port_terms(&self, j: usize) -> (f64, f64) {
        (self.dtau[j], self.damper[j])
    }

    /// The graph's joint efforts of the unperturbed evaluation.
    pub(crate) fn effort(&self, j: usize) -> f64 {
        self.tau[j]
    }

    /// Linearises the graph at the evaluation `run` just left in `s` (its state in `s.x`, its
    /// inputs in `s.u`, its rates in `s.dx`, its bond variables in `s.ws`) for a step `h`,
    /// with the joint rates `v`: the Jacobian blocks by forward differences, each part's
    /// `I − hA` factored, and the links' `Δτ` and `B`.
    pub(crate) fn prepare(
        &mut self,
        system: &System,
        links: &[JointLink],
        s: &mut Scratch,
        t: f64,
        v: &DVector<f64>,
        h: f64,
    ) -> Result<(), EvalError> {
        let n = self.x.len();
        self.x.copy_from_slice(&s.x[..n]);
        self.g.copy_from_slice(&s.dx[..n]);
        for (j, l) in links.iter().enumerate() {
            self.tau[j] = system.effort(&s.ws, l.bond)[0];
        }
        for c in 0..self.max_states {
            for p in self.parts.iter().filter(|p| c < p.states.len()) {
                let k = p.states[c];
                s.x[k] += state_step(self.x[k]);
            }
            system.rates(t, &s.x, &s.u, &mut s.ws, &mut s.dx)?;
            for p in self.parts.iter_mut().filter(|p| c < p.states.len()) {
                let k = p.states[c];
                let d = s.x[k] - self.x[k];
                s.x[k] = self.x[k];
                let n_p = p.states.len();
                for (i, &r) in p.states.iter().enumerate() {
                    p.m[i * n_p + c] = (s.dx[r] - self.g[r]) / d;
                }
                for (i, &j) in p.ports.iter().enumerate() {
                    let tau = system.effort(&s.ws, links[j].bond)[0];
                    p.tx[i * n_p + c] = (tau - self.tau[j]) / d;
                }
            }
        }
        for c in 0..self.max_ports {
            for p in self.parts.iter().filter(|p| c < p.ports.len()) {
                let l = &links[p.ports[c]];
                s.u[l.input] = l.sign * (v[l.dof] + rate_step(v[l.dof]));
            }
            system.rates(t, &s.x, &s.u, &mut s.ws, &mut s.dx)?;
            for p in self.parts.iter_mut().filter(|p| c < p.ports.len()) {
                let l = &links[p.ports[c]];
                let d = (v[l.dof] + rate_step(v[l.dof])) - v[l.dof];
                s.u[l.input] = l.sign * v[l.dof];
                let n_p = p.ports.len();
                for (i, &r) in p.states.iter().enumerate() {
                    p.z[i * n_p + c] = (s.dx[r] - self.g[r]) / d;
                }
                for (i, &j) in p.ports.iter().enumerate() {
                    let tau = system.effort(&s.ws, links[j].bond)[0];
                    p.tu[i * n_p + c] = (tau - self.tau[j]) / d;
                }
            }
        }
        self.dtau.fill(0.0);
        self.damper.fill(0.0);
        for p in &mut self.parts {
            solve_part(p, &self.g, h, &mut self.dtau, &mut self.damper);
        }
        self.prepared = Some(h);
        Ok(())
    }

    /// The rates of the linearly implicit update for the joint rates `v` and accelerations
    /// `vdot`, into `rates`; returns the energy its implicit terms removed [J] (see the module
    /// documentation). Does nothing, and returns 0, unless an evaluation was prepared.
    pub(crate) fn finish(
        &mut self,
        system: &System,
        links: &[JointLink],
        v: &DVector<f64>,
        vdot: &[f64],
        rates: &mut [f64],
    ) -> f64 {
        let Some(h) = self.prepared.take() else {
            return 0.0;
        };
        for p in self.parts.iter().filter(|p| p.implicit) {
            let n_p = p.ports.len();
            for (i, &r) in p.states.iter().enumerate() {
                let coupled: f64 = p
                    .ports
                    .iter()
                    .enumerate()
                    .map(|(c, &j)| p.z[i * n_p + c] * vdot[links[j].dof])
                    .sum();
                rates[r] = p.y[i] + h * coupled;
            }
        }
        let mechanism: f64 = links
            .iter()
            .enumerate()
            .map(|(j, l)| -h * (v[l.dof] + 0.5 * h * vdot[l.dof]) * self.dtau[j])
            .sum();
        let mut stores = 0.0;
        for (sign, r) in [(1.0, &self.g[..]), (-1.0, &rates[..])] {
            for ((t, &x), &rate) in self.tmp.iter_mut().zip(&self.x).zip(r) {
                *t = x + h * rate;
            }
            stores += sign * system.stored_energy(&self.tmp);
        }
        mechanism + stores
    }
}

/// `I − hA` factored, `y = (I − hA)⁻¹ g`, `Z = (I − hA)⁻¹ G`, and the part's ports' `Δτ` and
/// diagonal `B` added to `dtau` and `damper`; a part whose `I − hA` is singular stays explicit.
fn solve_part(p: &mut Part, g: &[f64], h: f64, dtau: &mut [f64], damper: &mut [f64]) {
    let (n, np) = (p.states.len(), p.ports.len());
    for (i, row) in p.m.chunks_mut(n.max(1)).enumerate().take(n) {
        for (c, a) in row.iter_mut().enumerate() {
            *a = if i == c { 1.0 } else { 0.0 } - h * *a;
        }
    }
    p.implicit = lu_in_place(&mut p.m, &mut p.perm, n);
    if !p.implicit {
        return;
    }
    for (i, &r) in p.states.iter().enumerate() {
        p.y[i] = g[r];
    }
    lu_solve(&p.m, &p.perm, n, &mut p.y, 1);
    lu_solve(&p.m, &p.perm, n, &mut p.z, np);
    for (i, &j) in p.ports.iter().enumerate() {
        let tx = &p.tx[i * n..(i + 1) * n];
        dtau[j] += h * tx.iter().zip(&p.y).map(|(a, b)| a * b).sum::<f64>();
        let coupled: f64 = (0..n).map(|k| tx[k] * p.z[k * np + i]).sum();
        damper[j] += (-p.tu[i * np + i] - h * coupled).max(0.0);
    }
}

/// LU factorisation with partial pivoting of the row-major `n × n` matrix `a`, in place
/// (`perm[k]`: the row swapped into row k at elimination step k). False if a pivot vanishes
/// (relative to the matrix's largest entry) or is not finite.
fn lu_in_place(a: &mut [f64], perm: &mut [usize], n: usize) -> bool {
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for k in 0..n {
        let (pivot_row, pivot) = (k..n)
            .map(|r| (r, a[r * n + k].abs()))
            .fold((k, -1.0), |best, c| if c.1 > best.1 { c } else { best });
        // A NaN pivot fails the first test too.
        if pivot.is_nan() || pivot <= 1e-14 * scale || !pivot.is_finite() {
            return false;
        }
        perm[k] = pivot_row;
        if pivot_row != k {
            for c in 0..n {
                a.swap(k * n + c, pivot_row * n + c);
            }
        }
        let d = a[k * n + k];
        for r in k + 1..n {
            let f = a[r * n + k] / d;
            a[r * n + k] = f;
            for c in k + 1..n {
                a[r * n + c] -= f * a[k * n + c];
            }
        }
    }
    true
}

/// Solves `A X = B` in place for the `m` right-hand sides of the row-major `n × m` matrix `b`,
/// with the factors of [`lu_in_place`].
fn lu_solve(lu: &[f64], perm: &[usize], n: usize, b: &mut [f64], m: usize) {
    for (k, &row) in perm.iter().enumerate().take(n) {
        if row != k {
            for c in 0..m {
                b.swap(k * m + c, row * m + c);
            }
        }
    }
    for r in 0..n {
        for k in 0..r {
            let f = lu[r * n + k];
            for c in 0..m {
                b[r * m + c] -= f * b[k * m + c];
            }
        }
    }
    for r in (0..n).rev() {
        for k in r + 1..n {
            let f = lu[r * n + k];
            for c in 0..m {
                b[r * m + c] -= f * b[k * m + c];
            }
        }
        let d = lu[r * n + r];
        for c in 0..m {
            b[r * m + c] /= d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lu_solve_inverts_a_pivoting_matrix() {
        // A zero leading entry forces a row swap; A x = b for x = (1, −2, 3) by hand.
        let a0 = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0];
        let x = [1.0, -2.0, 3.0];
        let mut b: Vec<f64> = (0..3)
            .map(|r| (0..3).map(|c| a0[r * 3 + c] * x[c]).sum())
            .collect();
        let (mut a, mut perm) = (a0.to_vec(), vec![0; 3]);
        assert!(lu_in_place(&mut a, &mut perm, 3));
        lu_solve(&a, &perm, 3, &mut b, 1);
        for (got, want) in b.iter().zip(x) {
            assert!((got - want).abs() < 1e-14, "{got} vs {want}");
        }
        // A singular matrix is refused.
        let mut s = vec![1.0, 2.0, 2.0, 4.0];
        assert!(!lu_in_place(&mut s, &mut [0; 2], 2));
    }
}
