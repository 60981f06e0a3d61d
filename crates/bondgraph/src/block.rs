//! Signal blocks: small functions of signals (gains, sums, limits, schedules), some with states of
//! their own (integrators, PI and PID controllers) that join the system's state vector.

use crate::controller::{PiController, PidController};
use crate::signal::SignalRef;
use crate::supply_limit::SupplyLimit;
use crate::time_table::TimeTable;

/// A signal block with one scalar output.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// `before` for t < `time_s`, `after` from then on.
    Step {
        time_s: f64,
        before: f64,
        after: f64,
    },
    /// `offset + amplitude · sin(2π frequency_hz t + phase_rad)`.
    Sine {
        amplitude: f64,
        frequency_hz: f64,
        phase_rad: f64,
        offset: f64,
    },
    /// A piecewise-linear function of time (a schedule), held constant beyond its ends.
    Table(TimeTable),
    /// `gain · input`.
    Gain { input: SignalRef, gain: f64 },
    /// `Σ weight · input`.
    Sum { terms: Vec<(SignalRef, f64)> },
    /// `input` clamped to `[lower, upper]`.
    Limit {
        input: SignalRef,
        lower: f64,
        upper: f64,
    },
    /// `∫ input dt`, starting at `initial`: one state (e.g. an encoder angle from a speed).
    Integrator { input: SignalRef, initial: f64 },
    /// A PI controller (one state).
    Pi(PiController),
    /// A PID controller with a filtered derivative (two states).
    Pid(PidController),
    /// A voltage command limited by the supply voltage and a current limit.
    SupplyLimit(SupplyLimit),
}

impl Block {
    /// The number of states the block adds to the system.
    pub fn n_states(&self) -> usize {
        match self {
            Block::Integrator { .. } | Block::Pi(_) => 1,
            Block::Pid(_) => 2,
            _ => 0,
        }
    }

    /// Initial values of the block's states.
    pub fn initial_states(&self, z: &mut [f64]) {
        match self {
            Block::Integrator { initial, .. } => z[0] = *initial,
            Block::Pi(_) | Block::Pid(_) => z.iter_mut().for_each(|v| *v = 0.0),
            _ => {}
        }
    }

    /// The signals the block reads (its dependencies in the computation order).
    pub fn inputs(&self) -> Vec<SignalRef> {
        match self {
            Block::Step { .. } | Block::Sine { .. } | Block::Table(_) => vec![],
            Block::Gain { input, .. } | Block::Limit { input, .. } => vec![*input],
            // The integrator's output is its state: it depends on its input only through ż.
            Block::Integrator { .. } => vec![],
            Block::Sum { terms } => terms.iter().map(|(s, _)| *s).collect(),
            Block::Pi(c) => vec![c.setpoint, c.measured],
            Block::Pid(c) => vec![c.setpoint, c.measured],
            Block::SupplyLimit(s) => vec![s.command, s.motor_speed],
        }
    }

    /// Every signal the block reads, including those that only drive its state rates.
    pub fn all_inputs(&self) -> Vec<SignalRef> {
        match self {
            Block::Integrator { input, .. } => vec![*input],
            _ => self.inputs(),
        }
    }

    /// The block's output at time `t`, with states `z`; `sig` reads an input signal.
    pub fn output(&self, t: f64, z: &[f64], sig: &impl Fn(SignalRef) -> f64) -> f64 {
        match self {
            Block::Step {
                time_s,
                before,
                after,
            } => {
                if t < *time_s {
                    *before
                } else {
                    *after
                }
            }
            Block::Sine {
                amplitude,
                frequency_hz,
                phase_rad,
                offset,
            } => offset + amplitude * (std::f64::consts::TAU * frequency_hz * t + phase_rad).sin(),
            Block::Table(table) => table.value_at(t),
            Block::Gain { input, gain } => gain * sig(*input),
            Block::Sum { terms } => terms.iter().map(|(s, w)| w * sig(*s)).sum(),
            Block::Limit {
                input,
                lower,
                upper,
            } => sig(*input).clamp(*lower, *upper),
            Block::Integrator { .. } => z[0],
            Block::Pi(c) => c.output(z, sig),
            Block::Pid(c) => c.output(z, sig),
            Block::SupplyLimit(s) => s.output(sig),
        }
    }

    /// The rates of the block's states.
    pub fn state_rates(&self, z: &[f64], sig: &impl Fn(SignalRef) -> f64, dz: &mut [f64]) {
        match self {
            Block::Integrator { input, .. } => dz[0] = sig(*input),
            Block::Pi(c) => c.state_rates(z, sig, dz),
            Block::Pid(c) => c.state_rates(z, sig, dz),
            _ => {}
        }
    }

    /// Checks the block's parameters.
    pub fn validate(&self) -> Result<(), String> {
        let all_finite = |vals: &[f64]| {
            if vals.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err("parameters must be finite".to_string())
            }
        };
        match self {
            Block::Step {
                time_s,
                before,
                after,
            } => all_finite(&[*time_s, *before, *after]),
            Block::Sine {
                amplitude,
                frequency_hz,
                phase_rad,
                offset,
            } => all_finite(&[*amplitude, *frequency_hz, *phase_rad, *offset]),
            // A TimeTable is validated when it is made.
            Block::Table(_) => Ok(()),
            Block::Gain { gain, .. } => all_finite(&[*gain]),
            Block::Sum { terms } => all_finite(&terms.iter().map(|t| t.1).collect::<Vec<_>>()),
            Block::Limit { lower, upper, .. } => {
                all_finite(&[*lower, *upper])?;
                if lower > upper {
                    return Err(format!("lower ({lower}) must not exceed upper ({upper})"));
                }
                Ok(())
            }
            Block::Integrator { initial, .. } => all_finite(&[*initial]),
            Block::Pi(c) => c.validate(),
            Block::Pid(c) => c.validate(),
            Block::SupplyLimit(s) => s.validate(),
        }
    }
}
