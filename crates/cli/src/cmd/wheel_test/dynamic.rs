//! `wheel-test --dynamic`: the wheel on the simulated carriage, with any of the wheel models.

use super::output::{LATERAL_CHART, SLIP_CHARTS, write_outputs};
use super::soil::resolve_soil;
use super::{Args, wong_reece_only_flag, wong_reece_spec};
use crate::cmd::Failure;
use anyhow::anyhow;
use roverdyn_contact::wheel_model::{HybridSpec, RigidSpec, WheelModelKind, WheelModelSpec};
use roverdyn_terramechanics::models::tangential_spring::KelvinVoigt;
use roverdyn_terramechanics::testbed;
use roverdyn_testbed::{DynamicTestbed, dynamic_wheel_test};
use std::process::ExitCode;

/// The wheel model on the dynamic rig, from `--model` and its flags, with the name of its
/// ground.
pub(super) fn rig_model(
    args: &Args,
    kind: WheelModelKind,
) -> anyhow::Result<(WheelModelSpec, String)> {
    if kind == WheelModelKind::WongReece {
        let spec = wong_reece_spec(args)?;
        let name = spec.soil.name.clone();
        return Ok((WheelModelSpec::WongReece(spec), name));
    }
    let model = &args.model;
    if let Some(flag) = wong_reece_only_flag(args) {
        anyhow::bail!("{flag}: applies to the wong-reece model only, not to {model}");
    }
    let required = |flag: &str, v: Option<f64>| {
        v.ok_or_else(|| anyhow!("missing parameter --{flag}: required by the {model} model"))
    };
    // Critical damping 2√(k m) of the mode each spring drives on the rig (see the flags' help).
    let vertical_mass_kg = args.load_n / 9.81;
    let kv = |k_flag: &str, k: Option<f64>, d: Option<f64>, mass_kg: f64| {
        let k = required(k_flag, k)?;
        let d = d.unwrap_or_else(|| 2.0 * (k.max(0.0) * mass_kg.max(0.0)).sqrt());
        anyhow::Ok(KelvinVoigt {
            stiffness_n_per_m: k,
            damping_n_s_per_m: d,
        })
    };
    let normal = kv(
        "normal-stiffness-n-per-m",
        args.normal_stiffness_n_per_m,
        args.normal_damping_n_s_per_m,
        vertical_mass_kg,
    )?;
    let tangential = kv(
        "tangential-stiffness-n-per-m",
        args.tangential_stiffness_n_per_m,
        args.tangential_damping_n_s_per_m,
        0.1 * vertical_mass_kg,
    )?;
    if kind == WheelModelKind::Hybrid {
        let soil = resolve_soil(args)?;
        let name = soil.name.clone();
        let hybrid = HybridSpec {
            soil,
            normal,
            tangential,
        };
        return Ok((WheelModelSpec::Hybrid(hybrid), name));
    }
    let friction_coefficient = required("friction-coefficient", args.friction_coefficient)?;
    let rigid = WheelModelSpec::Rigid(RigidSpec {
        normal,
        tangential,
        friction_coefficient,
    });
    Ok((rigid, format!("rigid ground, mu = {friction_coefficient}")))
}

/// The dynamic testbed: one time simulation per slip; prints what the steady-state mode prints,
/// except thrust and resistance, which a rig's force sensors cannot separate.
pub(super) fn run_dynamic(args: &Args, kind: WheelModelKind) -> anyhow::Result<ExitCode> {
    let bad = |e: anyhow::Error| Failure::BadInput.wrap(e);
    if args.passes != 1 || args.exit_angle_deg != 0.0 {
        return Err(bad(anyhow!(
            "--dynamic runs a single pass with exit angle 0; drop --passes and --exit-angle-deg"
        )));
    }
    let slip_angle_rad =
        testbed::check_slip_angle(roverdyn_units::rad_from_deg(args.slip_angle_deg))
            .map_err(|e| bad(anyhow::Error::from(e).context("--slip-angle-deg")))?;
    let (model, soil_name) = rig_model(args, kind).map_err(bad)?;
    let mut rig = DynamicTestbed::with_model(args.radius_m, args.width_m, args.load_n, model);
    rig.slip_angle_rad = slip_angle_rad;
    let points = dynamic_wheel_test(&rig, &args.slip).map_err(|e| Failure::BadInput.wrap(e))?;
    for p in points.iter().filter(|p| !p.settled(args.load_n)) {
        eprintln!(
            "warning: slip {}: the rig did not settle (the drawbar pull varies by {:.3} N over the \
             averaging window); its averages are not a steady state",
            p.slip_target, p.drawbar_pull_spread_n
        );
    }
    if args.json {
        for p in &points {
            println!("{}", serde_json::to_string(p)?);
        }
    } else {
        println!(
            "{:>8} {:>10} {:>11} {:>12} {:>14} {:>11} {:>15} {:>14}",
            "slip",
            "measured",
            "sinkage_m",
            "entry_deg",
            "drawbar_pull_n",
            "torque_nm",
            "lateral_force_n",
            "residual_j"
        );
        for p in &points {
            println!(
                "{:>8.3} {:>10.4} {:>11.5} {:>12.3} {:>14.3} {:>11.4} {:>15.3} {:>14.3e}",
                p.slip_target,
                p.slip,
                p.sinkage_m,
                roverdyn_units::deg_from_rad(p.entry_angle_rad),
                p.drawbar_pull_n,
                p.torque_nm,
                p.lateral_force_n,
                p.max_energy_residual_j
            );
        }
    }
    if let Some(dir) = &args.out {
        let rows: Vec<Vec<f64>> = points
            .iter()
            .map(|p| {
                vec![
                    p.slip_target,
                    p.slip,
                    p.sinkage_m,
                    p.entry_angle_rad,
                    p.drawbar_pull_n,
                    p.torque_nm,
                    p.lateral_force_n,
                    p.normal_force_n,
                ]
            })
            .collect();
        let columns = [
            "slip",
            "measured_slip",
            "sinkage_m",
            "entry_angle_rad",
            "drawbar_pull_n",
            "torque_nm",
            "lateral_force_n",
            "normal_force_n",
        ];
        let mut charts = SLIP_CHARTS.to_vec();
        if slip_angle_rad != 0.0 {
            charts.push(LATERAL_CHART);
        }
        write_outputs(dir, &soil_name, &columns, &rows, &charts)
            .map_err(|e| Failure::Output.wrap(e))?;
    }
    Ok(ExitCode::SUCCESS)
}
