//! The soil of a wheel test: a database entry, with inline flags overriding its values.

use super::Args;
use anyhow::{Context, anyhow};
use roverdyn_terramechanics::{Soil, SoilDatabase, SoilSpec};

/// The soil: a database entry with inline overrides, or entirely inline.
pub(super) fn resolve_soil(args: &Args) -> anyhow::Result<Soil> {
    let mut db = SoilDatabase::built_in()?;
    if let Some(path) = &args.soil_file {
        let text = roverdyn_io::read_input_text(path)
            .with_context(|| format!("--soil-file {}", path.display()))?;
        db.add_toml(&path.display().to_string(), &text)?;
    }
    let base = match &args.soil {
        Some(name) => Some(db.get(name)?.clone()),
        None => None,
    };
    let missing = |flag: &str| {
        anyhow!("missing parameter --{flag} (give it, or choose a soil with --soil NAME)")
    };
    let pick =
        |flag: &str, v: Option<f64>, from: Option<f64>| v.or(from).ok_or_else(|| missing(flag));
    let b = base.as_ref();
    let bekker = args.kc.is_some() || args.kphi.is_some();
    let reece = args.k1_pa.is_some() || args.k2_pa_per_m.is_some();
    if bekker && reece {
        anyhow::bail!(
            "give either the Bekker form (--kc --kphi) or the Reece form (--k1-pa --k2-pa-per-m), not both"
        );
    }
    use roverdyn_terramechanics::PressureSinkage as P;
    let (kc, kphi, k1, k2) = match (bekker, reece, b.map(|s| s.pressure)) {
        (true, _, base_p) => {
            let (bkc, bkphi) = match base_p {
                Some(P::Bekker {
                    kc_n_per_m_n_plus_1,
                    kphi_n_per_m_n_plus_2,
                }) => (Some(kc_n_per_m_n_plus_1), Some(kphi_n_per_m_n_plus_2)),
                _ => (None, None),
            };
            (
                Some(pick("kc", args.kc, bkc)?),
                Some(pick("kphi", args.kphi, bkphi)?),
                None,
                None,
            )
        }
        (_, true, base_p) => {
            let (bk1, bk2) = match base_p {
                Some(P::Reece { k1_pa, k2_pa_per_m }) => (Some(k1_pa), Some(k2_pa_per_m)),
                _ => (None, None),
            };
            (
                None,
                None,
                Some(pick("k1-pa", args.k1_pa, bk1)?),
                Some(pick("k2-pa-per-m", args.k2_pa_per_m, bk2)?),
            )
        }
        (
            false,
            false,
            Some(P::Bekker {
                kc_n_per_m_n_plus_1,
                kphi_n_per_m_n_plus_2,
            }),
        ) => (
            Some(kc_n_per_m_n_plus_1),
            Some(kphi_n_per_m_n_plus_2),
            None,
            None,
        ),
        (false, false, Some(P::Reece { k1_pa, k2_pa_per_m })) => {
            (None, None, Some(k1_pa), Some(k2_pa_per_m))
        }
        (false, false, None) => {
            return Err(missing("kc and --kphi (or --k1-pa and --k2-pa-per-m)"));
        }
    };
    let spec = SoilSpec {
        name: b.map_or_else(|| "inline".to_string(), |s| s.name.clone()),
        description: None,
        n: pick("n", args.n, b.map(|s| s.n))?,
        kc_n_per_m_n_plus_1: kc,
        kphi_n_per_m_n_plus_2: kphi,
        k1_pa: k1,
        k2_pa_per_m: k2,
        cohesion_pa: pick("cohesion-pa", args.cohesion_pa, b.map(|s| s.cohesion_pa))?,
        friction_angle_deg: pick(
            "friction-angle-deg",
            args.friction_angle_deg,
            b.map(|s| roverdyn_units::deg_from_rad(s.friction_angle_rad)),
        )?,
        shear_modulus_m: pick(
            "shear-modulus-m",
            args.shear_modulus_m,
            b.map(|s| s.shear_modulus_m),
        )?,
        lateral_shear_modulus_m: b.and_then(|s| s.lateral_shear_modulus_m),
        density_kg_per_m3: args
            .density_kg_per_m3
            .or(b.and_then(|s| s.density_kg_per_m3)),
        c1: b.and_then(|s| s.c1),
        c2: b.and_then(|s| s.c2),
        ku_pa_per_m: b.and_then(|s| s.ku_pa_per_m),
        citation: b.map_or_else(
            || "given on the command line".to_string(),
            |s| s.citation.clone(),
        ),
    };
    Ok(spec.to_soil("soil")?)
}
