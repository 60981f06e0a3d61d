//! Actuators: motor + gearbox + controller, driving a joint port or a load.
//!
//! - Drive actuator (a wheel): a PI speed loop on the gearbox output speed commands the
//!   motor voltage through the current-limited supply.
//! - Steering actuator: a PID position loop on the output angle, measured by an encoder (the
//!   integral of the gearbox output speed), commands the voltage likewise.

use super::dc_motor::{DcMotor, DcMotorParams, Supply, add_dc_motor};
use super::gearbox::{Gearbox, GearboxParams, add_gearbox};
use crate::block::Block;
use crate::builder::BondGraphBuilder;
use crate::controller::{PiController, PidController};
use crate::error::GraphError;
use crate::graph::{ElementKind, PortCausality};
use crate::ids::{BlockId, BondId, ElementId};
use crate::signal::SignalRef;

/// What the gearbox output drives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Load {
    /// A flow-in joint port: the multibody joint imposes q̇ and receives τ.
    JointPort,
    /// A rigid inertia with viscous damping, inside the bond graph (a test rig).
    Inertia {
        inertia_kg_m2: f64,
        damping_n_m_s_per_rad: f64,
    },
}

/// Handles to a drive actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveActuator {
    /// The motor.
    pub motor: DcMotor,
    /// The gearbox.
    pub gearbox: Gearbox,
    /// The PI speed controller (output: voltage command).
    pub controller: BlockId,
    /// The bond to the joint or load: effort = joint torque τ, flow = joint speed q̇.
    pub joint_bond: BondId,
    /// The joint port, for [`Load::JointPort`].
    pub port: Option<ElementId>,
}

/// Handles to a steering actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeringActuator {
    /// The motor.
    pub motor: DcMotor,
    /// The gearbox.
    pub gearbox: Gearbox,
    /// The PID position controller (output: voltage command).
    pub controller: BlockId,
    /// The encoder: the output angle, ∫ ω_out dt [rad].
    pub encoder: BlockId,
    /// The bond to the joint or load.
    pub joint_bond: BondId,
    /// The joint port, for [`Load::JointPort`].
    pub port: Option<ElementId>,
}

/// Connects the gearbox output shaft to the load; returns the joint bond and the port.
fn attach_load(
    b: &mut BondGraphBuilder,
    name: &str,
    shaft: ElementId,
    load: Load,
) -> (BondId, Option<ElementId>) {
    match load {
        Load::JointPort => {
            let port = b.add(
                format!("{name}.joint"),
                ElementKind::Port(PortCausality::FlowIn),
            );
            (
                b.named_bond(format!("{name}.b_joint"), shaft, port, 1),
                Some(port),
            )
        }
        Load::Inertia {
            inertia_kg_m2,
            damping_n_m_s_per_rad,
        } => {
            let j = b.add(format!("{name}.load_speed"), ElementKind::One);
            let inertia = b.add(
                format!("{name}.load_J"),
                ElementKind::inertia(inertia_kg_m2, 0.0),
            );
            let damper = b.add(
                format!("{name}.load_b"),
                ElementKind::resistor(damping_n_m_s_per_rad),
            );
            let bond = b.named_bond(format!("{name}.b_joint"), shaft, j, 1);
            b.named_bond(format!("{name}.b_load_J"), j, inertia, 1);
            b.named_bond(format!("{name}.b_load_b"), j, damper, 1);
            (bond, None)
        }
    }
}

/// Adds a wheel drive: PI speed control of the gearbox output to `speed_setpoint` [rad/s],
/// with gains `kp` [V·s/rad] and `ki` [V/rad].
#[allow(clippy::too_many_arguments)]
pub fn add_drive_actuator(
    b: &mut BondGraphBuilder,
    name: &str,
    motor: &DcMotorParams,
    gearbox: &GearboxParams,
    speed_setpoint: SignalRef,
    kp: f64,
    ki: f64,
    load: Load,
) -> Result<DriveActuator, GraphError> {
    // The controller reads a bond that does not exist yet: add it, then fill it in.
    let controller = b.block(
        format!("{name}.speed_pi"),
        Block::Step {
            time_s: 0.0,
            before: 0.0,
            after: 0.0,
        },
    );
    let m = add_dc_motor(
        b,
        name,
        motor,
        Supply::Limited(SignalRef::Block(controller)),
    )?;
    let g = add_gearbox(b, &format!("{name}.gear"), m.shaft, gearbox)?;
    b.set_block(
        controller,
        Block::Pi(PiController {
            setpoint: speed_setpoint,
            measured: SignalRef::flow(g.output_bond),
            kp,
            ki,
            output_min: -motor.voltage_max_v,
            output_max: motor.voltage_max_v,
        }),
    );
    let (joint_bond, port) = attach_load(b, name, g.shaft, load);
    Ok(DriveActuator {
        motor: m,
        gearbox: g,
        controller,
        joint_bond,
        port,
    })
}

/// Adds a steering actuator: PID position control of the output angle to `angle_setpoint`
/// [rad], gains `kp` [V/rad], `ki` [V/(rad·s)], `kd` [V·s/rad], derivative filter `tau_d_s`.
#[allow(clippy::too_many_arguments)]
pub fn add_steering_actuator(
    b: &mut BondGraphBuilder,
    name: &str,
    motor: &DcMotorParams,
    gearbox: &GearboxParams,
    angle_setpoint: SignalRef,
    gains: [f64; 3],
    tau_d_s: f64,
    load: Load,
) -> Result<SteeringActuator, GraphError> {
    let placeholder = Block::Step {
        time_s: 0.0,
        before: 0.0,
        after: 0.0,
    };
    let controller = b.block(format!("{name}.angle_pid"), placeholder.clone());
    let encoder = b.block(format!("{name}.encoder"), placeholder);
    let m = add_dc_motor(
        b,
        name,
        motor,
        Supply::Limited(SignalRef::Block(controller)),
    )?;
    let g = add_gearbox(b, &format!("{name}.gear"), m.shaft, gearbox)?;
    b.set_block(
        encoder,
        Block::Integrator {
            input: SignalRef::flow(g.output_bond),
            initial: 0.0,
        },
    );
    b.set_block(
        controller,
        Block::Pid(PidController {
            setpoint: angle_setpoint,
            measured: SignalRef::Block(encoder),
            kp: gains[0],
            ki: gains[1],
            kd: gains[2],
            derivative_filter_s: tau_d_s,
            output_min: -motor.voltage_max_v,
            output_max: motor.voltage_max_v,
        }),
    );
    let (joint_bond, port) = attach_load(b, name, g.shaft, load);
    Ok(SteeringActuator {
        motor: m,
        gearbox: g,
        controller,
        encoder,
        joint_bond,
        port,
    })
}
