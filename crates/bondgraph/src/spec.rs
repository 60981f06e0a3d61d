//! The TOML bond-graph format: raw file → validated [`BondGraph`] → [`System`].
//!
//! ```toml
//! inputs = ["throttle"]            # named scalar external inputs (optional)
//!
//! [[element]]
//! name = "Ra"
//! type = "R"                       # Se Sf MSe MSf R C I TF MTF GY MGY 0 1 switch port
//! resistance_ohm = 0.299
//!
//! [[bond]]
//! from = "j_el"                    # the half-arrow points from `from` to `to`
//! to = "Ra"
//! name = "b_ra"                    # optional, default "b<index>"
//! dim = 1                          # optional
//!
//! [[block]]
//! name = "speed_pi"
//! type = "pi"
//! setpoint = 10.0                  # a number, or a signal string
//! measured = "flow:b_out"
//! kp = 0.5
//! ki = 5.0
//! output_min = -24.0
//! output_max = 24.0
//! ```
//!
//! Parameters, one of each group per element (SI, the unit in the key):
//! - `Se`: `effort`; `Sf`: `flow` (a number, or an array for vector bonds);
//!   `MSe`, `MSf`: `signal` (a signal string, or an array of them).
//! - `R`: `resistance_ohm` | `damping_n_s_per_m` | `damping_n_m_s_per_rad` | `resistance`
//!   (generic) | `law` | `matrix`.
//! - `C` (`e = k q`): `capacitance_f` (k = 1/C) | `stiffness_n_per_m` | `stiffness_n_m_per_rad`
//!   | `stiffness` | `law` | `stiffness_matrix`; optional `initial_state` (q).
//! - `I` (`f = p / m`): `inductance_h` | `mass_kg` | `inertia_kg_m2` | `inertance` | `law`
//!   (f = Φ(p)) | `mass_matrix`; optional `initial_state` (p).
//! - `TF` (`f₂ = m f₁`, `e₁ = m e₂`): `ratio` | `matrix` (port 2 × port 1); `MTF`: `signal`.
//! - `GY` (`e₂ = r f₁`, `e₁ = r f₂`): `ratio` | `torque_constant_n_m_per_a` | `matrix`;
//!   `MGY`: `signal`.
//! - `switch`: `closed` (a signal; closed when > 0). `port`: `causality = "flow_in" | "effort_in"`.
//! - `law` tables: `{ kind = "linear", gain }`, `{ kind = "polynomial", coefficients = [c0, c1, …] }`,
//!   `{ kind = "tanh_friction", coulomb, viscous, velocity_scale }`, `{ kind = "sine", amplitude }`.
//!
//! Signals: `"time"`, `"input:NAME"`, `"effort:BOND"`, `"flow:BOND"` (`"flow:BOND[k]"` for a
//! component), `"state:ELEMENT"` (`[k]` likewise), `"block:NAME"`, or a number.
//!
//! Blocks: `step` (time_s, before, after), `sine` (amplitude, frequency_hz, phase_rad, offset),
//! `table` (time_s, values: piecewise linear in time, held beyond the ends), `gain` (input, gain), `sum` (inputs, weights), `limit` (input, lower, upper), `integrator`
//! (input, initial), `pi` (setpoint, measured, kp, ki, output_min, output_max), `pid` (the PI
//! fields and kd, derivative_filter_s), `supply_limit` (command, motor_speed,
//! torque_constant_n_m_per_a, resistance_ohm, voltage_max_v, current_max_a).

use crate::block::Block;
use crate::builder::BondGraphBuilder;
use crate::controller::{PiController, PidController};
use crate::error::{GraphError, SystemError};
use crate::graph::{BondGraph, ElementKind, Modulus, PortCausality, SourceValue};
use crate::ids::{BlockId, BondId, ElementId, InputId};
use crate::law::{Law, ScalarLaw};
use crate::signal::SignalRef;
use crate::supply_limit::SupplyLimit;
use crate::system::System;
use crate::time_table::TimeTable;
use nalgebra::DMatrix;
use serde::Deserialize;
use serde::de::DeserializeOwned;
use std::path::Path;
use thiserror::Error;

/// A bond-graph file that cannot be loaded.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpecError {
    /// The file cannot be read.
    #[error("cannot read {path}: {reason}")]
    Io { path: String, reason: String },
    /// The TOML does not parse, or the top level has unknown keys.
    #[error("invalid TOML: {0}")]
    Toml(String),
    /// A field is missing, unknown or invalid; `path` names the item (`element[2] 'Ra' (R)`).
    #[error("{path}: {reason}")]
    Field { path: String, reason: String },
    /// The graph is structurally invalid.
    #[error(transparent)]
    Graph(#[from] GraphError),
    /// The graph cannot be simulated.
    #[error(transparent)]
    System(#[from] SystemError),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[serde(default)]
    inputs: Vec<String>,
    #[serde(default, rename = "element")]
    elements: Vec<toml::Table>,
    #[serde(default, rename = "bond")]
    bonds: Vec<RawBond>,
    #[serde(default, rename = "block")]
    blocks: Vec<toml::Table>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBond {
    from: String,
    to: String,
    #[serde(default)]
    name: Option<String>,
    #[serde(default = "one")]
    dim: usize,
}

fn one() -> usize {
    1
}

/// A number or an array of numbers.
#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum Values {
    One(f64),
    Many(Vec<f64>),
}

impl Values {
    fn to_vec(&self) -> Vec<f64> {
        match self {
            Values::One(v) => vec![*v],
            Values::Many(v) => v.clone(),
        }
    }
}

/// A signal string or a number.
#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum RawSignal {
    Number(f64),
    Text(String),
}

/// One signal or an array of them.
#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum RawSignals {
    One(RawSignal),
    Many(Vec<RawSignal>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SeRaw {
    effort: Values,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SfRaw {
    flow: Values,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModulatedRaw {
    signal: RawSignals,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RRaw {
    resistance_ohm: Option<f64>,
    damping_n_s_per_m: Option<f64>,
    damping_n_m_s_per_rad: Option<f64>,
    resistance: Option<f64>,
    law: Option<ScalarLaw>,
    matrix: Option<Vec<Vec<f64>>>,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CRaw {
    capacitance_f: Option<f64>,
    stiffness_n_per_m: Option<f64>,
    stiffness_n_m_per_rad: Option<f64>,
    stiffness: Option<f64>,
    law: Option<ScalarLaw>,
    stiffness_matrix: Option<Vec<Vec<f64>>>,
    initial_state: Option<Values>,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct IRaw {
    inductance_h: Option<f64>,
    mass_kg: Option<f64>,
    inertia_kg_m2: Option<f64>,
    inertance: Option<f64>,
    law: Option<ScalarLaw>,
    mass_matrix: Option<Vec<Vec<f64>>>,
    initial_state: Option<Values>,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TfRaw {
    ratio: Option<f64>,
    matrix: Option<Vec<Vec<f64>>>,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GyRaw {
    ratio: Option<f64>,
    torque_constant_n_m_per_a: Option<f64>,
    matrix: Option<Vec<Vec<f64>>>,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SwitchRaw {
    closed: RawSignal,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PortRaw {
    causality: String,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Empty {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepRaw {
    time_s: f64,
    before: f64,
    after: f64,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TableRaw {
    time_s: Vec<f64>,
    values: Vec<f64>,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SineRaw {
    amplitude: f64,
    frequency_hz: f64,
    #[serde(default)]
    phase_rad: f64,
    #[serde(default)]
    offset: f64,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GainRaw {
    input: RawSignal,
    gain: f64,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SumRaw {
    inputs: Vec<RawSignal>,
    weights: Vec<f64>,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitRaw {
    input: RawSignal,
    lower: f64,
    upper: f64,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct IntegratorRaw {
    input: RawSignal,
    #[serde(default)]
    initial: f64,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PiRaw {
    setpoint: RawSignal,
    measured: RawSignal,
    kp: f64,
    ki: f64,
    output_min: f64,
    output_max: f64,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PidRaw {
    setpoint: RawSignal,
    measured: RawSignal,
    kp: f64,
    ki: f64,
    kd: f64,
    derivative_filter_s: f64,
    output_min: f64,
    output_max: f64,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SupplyLimitRaw {
    command: RawSignal,
    motor_speed: RawSignal,
    torque_constant_n_m_per_a: f64,
    resistance_ohm: f64,
    voltage_max_v: f64,
    current_max_a: f64,
}

const ELEMENT_TYPES: &str = "Se, Sf, MSe, MSf, R, C, I, TF, MTF, GY, MGY, 0, 1, switch, port";
const BLOCK_TYPES: &str = "step, sine, table, gain, sum, limit, integrator, pi, pid, supply_limit";

/// Names resolved to ids, for signal strings.
struct Names {
    elements: Vec<String>,
    bonds: Vec<String>,
    blocks: Vec<String>,
    inputs: Vec<String>,
}

impl Names {
    fn signal(&self, raw: &RawSignal) -> Result<SignalRef, String> {
        let text = match raw {
            RawSignal::Number(v) => return Ok(SignalRef::Constant(*v)),
            RawSignal::Text(t) => t.trim(),
        };
        if text == "time" {
            return Ok(SignalRef::Time);
        }
        if let Ok(v) = text.parse::<f64>() {
            return Ok(SignalRef::Constant(v));
        }
        let (kind, rest) = text
            .split_once(':')
            .ok_or_else(|| format!("signal '{text}' is not 'time', a number or 'kind:name'"))?;
        let (name, component) = match rest.split_once('[') {
            Some((n, c)) => {
                let c = c
                    .strip_suffix(']')
                    .and_then(|c| c.parse::<usize>().ok())
                    .ok_or_else(|| format!("signal '{text}': bad component index"))?;
                (n, c)
            }
            None => (rest, 0),
        };
        let find = |list: &[String], what: &str| {
            list.iter()
                .position(|n| n == name)
                .ok_or_else(|| format!("signal '{text}' names no {what} '{name}'"))
        };
        match kind {
            "input" => Ok(SignalRef::Input(InputId(find(&self.inputs, "input")?))),
            "effort" => Ok(SignalRef::Effort {
                bond: BondId(find(&self.bonds, "bond")?),
                component,
            }),
            "flow" => Ok(SignalRef::Flow {
                bond: BondId(find(&self.bonds, "bond")?),
                component,
            }),
            "state" => Ok(SignalRef::State {
                element: ElementId(find(&self.elements, "element")?),
                component,
            }),
            "block" => Ok(SignalRef::Block(BlockId(find(&self.blocks, "block")?))),
            _ => Err(format!(
                "signal '{text}': unknown kind '{kind}' (expected input, effort, flow, state, block)"
            )),
        }
    }

    fn signals(&self, raw: &RawSignals) -> Result<Vec<SignalRef>, String> {
        match raw {
            RawSignals::One(s) => Ok(vec![self.signal(s)?]),
            RawSignals::Many(v) => v.iter().map(|s| self.signal(s)).collect(),
        }
    }
}

/// Reads and validates a bond-graph file.
pub fn load(path: &Path) -> Result<BondGraph, SpecError> {
    let text = roverdyn_io::read_input_text(path).map_err(|e| SpecError::Io {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    parse(&text)
}

/// Reads a bond-graph file and builds its state equations.
pub fn load_system(path: &Path) -> Result<System, SpecError> {
    Ok(System::new(load(path)?)?)
}

/// Parses and validates bond-graph TOML.
pub fn parse(text: &str) -> Result<BondGraph, SpecError> {
    Ok(parse_builder(text)?.build()?)
}

/// Parses bond-graph TOML into a builder, for callers that add more before building (the
/// drivetrain section's actuator shorthand). Field errors are reported here; the graph's
/// structure is validated by [`BondGraphBuilder::build`].
pub fn parse_builder(text: &str) -> Result<BondGraphBuilder, SpecError> {
    let raw: RawFile = toml::from_str(text).map_err(|e| SpecError::Toml(e.to_string()))?;
    let mut heads = Vec::new();
    for (i, t) in raw.elements.iter().enumerate() {
        heads.push(head(t, &format!("element[{i}]"))?);
    }
    let mut block_heads = Vec::new();
    for (i, t) in raw.blocks.iter().enumerate() {
        block_heads.push(head(t, &format!("block[{i}]"))?);
    }
    let names = Names {
        elements: heads.iter().map(|h| h.0.clone()).collect(),
        bonds: raw
            .bonds
            .iter()
            .enumerate()
            .map(|(i, b)| b.name.clone().unwrap_or_else(|| format!("b{i}")))
            .collect(),
        blocks: block_heads.iter().map(|h| h.0.clone()).collect(),
        inputs: raw.inputs.clone(),
    };
    let mut b = BondGraphBuilder::new();
    for name in &raw.inputs {
        b.input(name.clone());
    }
    for (i, (t, (name, ty))) in raw.elements.iter().zip(&heads).enumerate() {
        let path = format!("element[{i}] '{name}' ({ty})");
        let kind = element_kind(t, ty, &names).map_err(|reason| SpecError::Field {
            path: path.clone(),
            reason,
        })?;
        b.add(name.clone(), kind);
    }
    for (i, rb) in raw.bonds.iter().enumerate() {
        let path = format!("bond[{i}] '{}'", names.bonds[i]);
        let end = |which: &str, n: &str| {
            names
                .elements
                .iter()
                .position(|e| e == n)
                .map(ElementId)
                .ok_or_else(|| SpecError::Field {
                    path: path.clone(),
                    reason: format!("'{which}' names no element '{n}' (a bond to nowhere)"),
                })
        };
        let from = end("from", &rb.from)?;
        let to = end("to", &rb.to)?;
        b.named_bond(names.bonds[i].clone(), from, to, rb.dim);
    }
    for (i, (t, (name, ty))) in raw.blocks.iter().zip(&block_heads).enumerate() {
        let path = format!("block[{i}] '{name}' ({ty})");
        let block = block(t, ty, &names).map_err(|reason| SpecError::Field { path, reason })?;
        b.block(name.clone(), block);
    }
    Ok(b)
}

/// The `name` and `type` of an element or block table.
fn head(t: &toml::Table, path: &str) -> Result<(String, String), SpecError> {
    let get = |key: &str| match t.get(key) {
        Some(toml::Value::String(s)) => Ok(s.clone()),
        Some(_) => Err(SpecError::Field {
            path: path.to_string(),
            reason: format!("'{key}' must be a string"),
        }),
        None => Err(SpecError::Field {
            path: path.to_string(),
            reason: format!("missing '{key}'"),
        }),
    };
    Ok((get("name")?, get("type")?))
}

/// Deserialises the table without `name` and `type` into a type's own fields.
fn fields<T: DeserializeOwned>(t: &toml::Table) -> Result<T, String> {
    let mut rest = t.clone();
    rest.remove("name");
    rest.remove("type");
    toml::Value::Table(rest)
        .try_into::<T>()
        .map_err(|e| e.to_string().trim().to_string())
}

/// Exactly one of a group of alternative parameters.
fn exactly_one<T>(options: Vec<(&str, Option<T>)>) -> Result<(String, T), String> {
    let names: Vec<String> = options.iter().map(|(n, _)| n.to_string()).collect();
    let mut given: Vec<(String, T)> = options
        .into_iter()
        .filter_map(|(n, v)| v.map(|v| (n.to_string(), v)))
        .collect();
    if given.len() != 1 {
        return Err(format!(
            "needs exactly one of {}, got {}",
            roverdyn_io::names::list(&names),
            given.len()
        ));
    }
    Ok(given.remove(0))
}

fn matrix(rows: &[Vec<f64>]) -> Result<DMatrix<f64>, String> {
    let n = rows.len();
    let m = rows.first().map_or(0, |r| r.len());
    if n == 0 || m == 0 || rows.iter().any(|r| r.len() != m) {
        return Err("a matrix must be a non-empty list of rows of equal length".into());
    }
    Ok(DMatrix::from_fn(n, m, |i, j| rows[i][j]))
}

fn positive(name: &str, v: f64) -> Result<f64, String> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{name} must be > 0, got {v}"))
    }
}

/// The element of type `ty` from its table; `names` resolves the signals it reads.
fn element_kind(t: &toml::Table, ty: &str, names: &Names) -> Result<ElementKind, String> {
    Ok(match ty {
        "Se" => ElementKind::Se(SourceValue::Constant(fields::<SeRaw>(t)?.effort.to_vec())),
        "Sf" => ElementKind::Sf(SourceValue::Constant(fields::<SfRaw>(t)?.flow.to_vec())),
        "MSe" => ElementKind::Se(SourceValue::Signals(
            names.signals(&fields::<ModulatedRaw>(t)?.signal)?,
        )),
        "MSf" => ElementKind::Sf(SourceValue::Signals(
            names.signals(&fields::<ModulatedRaw>(t)?.signal)?,
        )),
        "R" => resistor(t)?,
        "C" => capacitor(t)?,
        "I" => inertia(t)?,
        "TF" | "GY" => two_port(t, ty)?,
        "MTF" | "MGY" => modulated_two_port(t, ty, names)?,
        "0" | "zero" => {
            fields::<Empty>(t)?;
            ElementKind::Zero
        }
        "1" | "one" => {
            fields::<Empty>(t)?;
            ElementKind::One
        }
        "switch" => ElementKind::Switch {
            closed: names.signal(&fields::<SwitchRaw>(t)?.closed)?,
        },
        "port" => port(t)?,
        other => {
            return Err(format!(
                "unknown element type '{other}' (expected one of {ELEMENT_TYPES})"
            ));
        }
    })
}

/// An R: one scalar (named for its domain), a law, or a damping matrix.
fn resistor(t: &toml::Table) -> Result<ElementKind, String> {
    let r: RRaw = fields(t)?;
    let scalar = exactly_one(vec![
        ("resistance_ohm", r.resistance_ohm),
        ("damping_n_s_per_m", r.damping_n_s_per_m),
        ("damping_n_m_s_per_rad", r.damping_n_m_s_per_rad),
        ("resistance", r.resistance),
    ]);
    let none = no_scalar(&r_names(&r));
    Ok(match (r.law, r.matrix, scalar) {
        (Some(law), None, Err(_)) if none => ElementKind::R(Law::Scalar(law)),
        (None, Some(m), Err(_)) if none => ElementKind::R(Law::matrix(matrix(&m)?)),
        (None, None, Ok((name, v))) => {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!("{name} must be >= 0, got {v}"));
            }
            ElementKind::R(Law::linear(v))
        }
        _ => {
            return Err("needs exactly one of resistance_ohm, damping_n_s_per_m, \
                 damping_n_m_s_per_rad, resistance, law, matrix"
                .into());
        }
    })
}

/// A C: a capacitance or stiffness (named for its domain), a law, or a stiffness matrix.
fn capacitor(t: &toml::Table) -> Result<ElementKind, String> {
    let c: CRaw = fields(t)?;
    let (law, dim) = storage_law(
        vec![
            (
                "capacitance_f",
                c.capacitance_f
                    .map(|v| positive("capacitance_f", v).map(|v| 1.0 / v)),
            ),
            (
                "stiffness_n_per_m",
                c.stiffness_n_per_m
                    .map(|v| positive("stiffness_n_per_m", v)),
            ),
            (
                "stiffness_n_m_per_rad",
                c.stiffness_n_m_per_rad
                    .map(|v| positive("stiffness_n_m_per_rad", v)),
            ),
            ("stiffness", c.stiffness.map(|v| positive("stiffness", v))),
        ],
        c.law,
        c.stiffness_matrix.as_deref(),
        "stiffness_matrix",
        false,
    )?;
    Ok(ElementKind::C {
        law,
        initial: initial(c.initial_state, dim),
    })
}

/// An I: an inductance, mass, inertia or inertance, a law, or a mass matrix.
fn inertia(t: &toml::Table) -> Result<ElementKind, String> {
    let i: IRaw = fields(t)?;
    let (law, dim) = storage_law(
        vec![
            (
                "inductance_h",
                i.inductance_h
                    .map(|v| positive("inductance_h", v).map(|v| 1.0 / v)),
            ),
            (
                "mass_kg",
                i.mass_kg.map(|v| positive("mass_kg", v).map(|v| 1.0 / v)),
            ),
            (
                "inertia_kg_m2",
                i.inertia_kg_m2
                    .map(|v| positive("inertia_kg_m2", v).map(|v| 1.0 / v)),
            ),
            (
                "inertance",
                i.inertance
                    .map(|v| positive("inertance", v).map(|v| 1.0 / v)),
            ),
        ],
        i.law,
        i.mass_matrix.as_deref(),
        "mass_matrix",
        true,
    )?;
    Ok(ElementKind::I {
        law,
        initial: initial(i.initial_state, dim),
    })
}

/// A TF or GY with a constant modulus: a ratio (or a torque constant) or a matrix.
fn two_port(t: &toml::Table, ty: &str) -> Result<ElementKind, String> {
    let (ratio, m) = if ty == "TF" {
        let r: TfRaw = fields(t)?;
        (vec![("ratio", r.ratio)], r.matrix)
    } else {
        let r: GyRaw = fields(t)?;
        (
            vec![
                ("ratio", r.ratio),
                ("torque_constant_n_m_per_a", r.torque_constant_n_m_per_a),
            ],
            r.matrix,
        )
    };
    let modulus = match m {
        Some(rows) => {
            if ratio.iter().any(|(_, v)| v.is_some()) {
                return Err("give either a matrix or a ratio, not both".into());
            }
            Modulus::Matrix(matrix(&rows)?)
        }
        None => Modulus::Constant(exactly_one(ratio)?.1),
    };
    Ok(if ty == "TF" {
        ElementKind::Tf(modulus)
    } else {
        ElementKind::Gy(modulus)
    })
}

/// An MTF or MGY, modulated by one scalar signal.
fn modulated_two_port(t: &toml::Table, ty: &str, names: &Names) -> Result<ElementKind, String> {
    let s = names.signals(&fields::<ModulatedRaw>(t)?.signal)?;
    if s.len() != 1 {
        return Err("a modulated two-port takes one scalar signal".into());
    }
    let modulus = Modulus::Signal(s[0]);
    Ok(if ty == "MTF" {
        ElementKind::Tf(modulus)
    } else {
        ElementKind::Gy(modulus)
    })
}

/// A port to an external component, with the causality it imposes.
fn port(t: &toml::Table) -> Result<ElementKind, String> {
    match fields::<PortRaw>(t)?.causality.as_str() {
        "flow_in" => Ok(ElementKind::Port(PortCausality::FlowIn)),
        "effort_in" => Ok(ElementKind::Port(PortCausality::EffortIn)),
        other => Err(format!(
            "causality must be \"flow_in\" or \"effort_in\", got \"{other}\""
        )),
    }
}

fn r_names(r: &RRaw) -> [Option<f64>; 4] {
    [
        r.resistance_ohm,
        r.damping_n_s_per_m,
        r.damping_n_m_s_per_rad,
        r.resistance,
    ]
}

fn no_scalar(v: &[Option<f64>]) -> bool {
    v.iter().all(|x| x.is_none())
}

type Scalar<'a> = (&'a str, Option<Result<f64, String>>);

/// A storage law from its alternatives; returns it with its dimension.
fn storage_law(
    scalars: Vec<Scalar>,
    law: Option<ScalarLaw>,
    mat: Option<&[Vec<f64>]>,
    mat_name: &str,
    invert_matrix: bool,
) -> Result<(Law, usize), String> {
    let n_given = scalars.iter().filter(|s| s.1.is_some()).count()
        + usize::from(law.is_some())
        + usize::from(mat.is_some());
    if n_given != 1 {
        let mut names: Vec<&str> = scalars.iter().map(|s| s.0).collect();
        names.extend(["law", mat_name]);
        return Err(format!(
            "needs exactly one of {}, got {n_given}",
            roverdyn_io::names::list(&names)
        ));
    }
    if let Some(rows) = mat {
        let m = matrix(rows)?;
        let n = m.nrows();
        let k = if invert_matrix {
            // f = M⁻¹ p for a mass matrix.
            m.try_inverse()
                .ok_or_else(|| format!("{mat_name} must be invertible"))?
        } else {
            m
        };
        return Ok((Law::matrix(k), n));
    }
    if let Some(l) = law {
        return Ok((Law::Scalar(l), 1));
    }
    let gain = scalars
        .into_iter()
        .find_map(|s| s.1)
        .unwrap_or(Err("no parameter".into()))?;
    Ok((Law::linear(gain), 1))
}

/// Initial state of a storage element; the dimension check happens when the graph is built.
fn initial(v: Option<Values>, dim: usize) -> Vec<f64> {
    v.map(|v| v.to_vec()).unwrap_or_else(|| vec![0.0; dim])
}

fn block(t: &toml::Table, ty: &str, names: &Names) -> Result<Block, String> {
    let s = |r: &RawSignal| names.signal(r);
    Ok(match ty {
        "step" => {
            let r: StepRaw = fields(t)?;
            Block::Step {
                time_s: r.time_s,
                before: r.before,
                after: r.after,
            }
        }
        "sine" => {
            let r: SineRaw = fields(t)?;
            Block::Sine {
                amplitude: r.amplitude,
                frequency_hz: r.frequency_hz,
                phase_rad: r.phase_rad,
                offset: r.offset,
            }
        }
        "table" => {
            let r: TableRaw = fields(t)?;
            Block::Table(TimeTable::new(r.time_s, r.values)?)
        }
        "gain" => {
            let r: GainRaw = fields(t)?;
            Block::Gain {
                input: s(&r.input)?,
                gain: r.gain,
            }
        }
        "sum" => {
            let r: SumRaw = fields(t)?;
            if r.inputs.len() != r.weights.len() {
                return Err(format!(
                    "inputs ({}) and weights ({}) must have the same length",
                    r.inputs.len(),
                    r.weights.len()
                ));
            }
            let terms = r
                .inputs
                .iter()
                .zip(&r.weights)
                .map(|(i, w)| Ok((s(i)?, *w)))
                .collect::<Result<_, String>>()?;
            Block::Sum { terms }
        }
        "limit" => {
            let r: LimitRaw = fields(t)?;
            Block::Limit {
                input: s(&r.input)?,
                lower: r.lower,
                upper: r.upper,
            }
        }
        "integrator" => {
            let r: IntegratorRaw = fields(t)?;
            Block::Integrator {
                input: s(&r.input)?,
                initial: r.initial,
            }
        }
        "pi" => {
            let r: PiRaw = fields(t)?;
            Block::Pi(PiController {
                setpoint: s(&r.setpoint)?,
                measured: s(&r.measured)?,
                kp: r.kp,
                ki: r.ki,
                output_min: r.output_min,
                output_max: r.output_max,
            })
        }
        "pid" => {
            let r: PidRaw = fields(t)?;
            Block::Pid(PidController {
                setpoint: s(&r.setpoint)?,
                measured: s(&r.measured)?,
                kp: r.kp,
                ki: r.ki,
                kd: r.kd,
                derivative_filter_s: r.derivative_filter_s,
                output_min: r.output_min,
                output_max: r.output_max,
            })
        }
        "supply_limit" => {
            let r: SupplyLimitRaw = fields(t)?;
            Block::SupplyLimit(SupplyLimit {
                command: s(&r.command)?,
                motor_speed: s(&r.motor_speed)?,
                torque_constant_n_m_per_a: r.torque_constant_n_m_per_a,
                resistance_ohm: r.resistance_ohm,
                voltage_max_v: r.voltage_max_v,
                current_max_a: r.current_max_a,
            })
        }
        other => {
            return Err(format!(
                "unknown block type '{other}' (expected one of {BLOCK_TYPES})"
            ));
        }
    })
}
