//! Generated Mars-like rock fields, `[[contact.rock_fields]]`, expanded into ordinary
//! `[[contact.obstacles]]` before anything else sees the section, so the contacts, the scene
//! and the viewer handle the rocks unchanged.
//!
//! The size law is the rock model of Golombek & Rapp (1997, J. Geophys. Res. 102(E2),
//! 4117–4129), also used by Golombek et al. (2003, J. Geophys. Res. 108(E12), 8086): the
//! cumulative fractional area covered by rocks of diameter ≥ D is
//! `F_k(D) = k exp(−q(k) D)`, `q(k) = 1.79 + 0.152 / k` (D in metres, k the total rock
//! abundance, the area fraction covered by all rocks). The rocks of diameters in [D, D + dD]
//! cover `−F_k′(D) dD = k q e^{−qD} dD` of the ground, so their number per square metre is
//! `n(D) dD = k q e^{−qD} / (π D² / 4) dD`.
//!
//! A field draws its diameters from n(D) truncated to `[diameter_min_m, diameter_max_m]` by
//! rejection: a proposal with density ∝ 1/D² (1/D uniform, so D by inversion) accepted with
//! probability `e^{−q (D − D_min)}`, which is exact for n(D) ∝ e^{−qD}/D². The number of rocks
//! is the expected count `A ∫ n(D) dD` over the region's area A, rounded (a fixed count, not
//! a Poisson draw, so a field's size does not depend on the seed). Positions are uniform over
//! the region; rocks may overlap (the law counts each rock's own area, and overlapping spheres
//! are a valid obstacle set). Each rock is a sphere of diameter D whose top stands
//! `height_fraction · D` above the ground (Golombek et al. 2003: rock heights are about half
//! their diameters, the default 0.5, which puts the sphere's centre on the ground). The ground
//! is `ground_height_m` when it is written, and otherwise the terrain's own height h(x, y) under
//! the rock's centre (a DEM, hills, a formula; 0 without a terrain), so a field drawn over an
//! elevation map sits on it. On a slope the sphere's centre is then at the local ground, and
//! the rock is buried deeper on its uphill side, as a rock that has settled into a slope is.
//!
//! The random numbers come from our own SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable
//! pseudorandom number generators", OOPSLA; the constants of Vigna's public-domain reference),
//! seeded by the field's `seed`: the same seed gives the same field on every machine.

use crate::checks::{geometry_error, non_negative, positive};
use crate::error::ContactError;
use crate::section::{ContactSection, ObstacleContactSpec};
use roverdyn_geometry::shapes::EnvironmentSurface;
use roverdyn_geometry::spec::ObstacleShapeSpec;
use serde::Deserialize;
use std::path::Path;

/// The most rocks one field may hold: each rock is a contact pair per wheel, recorded and
/// evaluated every step, so more would make a run unusably slow rather than more accurate.
pub const MAX_ROCKS_PER_FIELD: usize = 5000;

/// Points of the composite Simpson rule for the expected count; the integrand e^{−qD}/D² is
/// smooth on [D_min, D_max] with D_min > 0, so 2000 intervals reach round-off.
const SIMPSON_INTERVALS: usize = 2000;

/// `[[contact.rock_fields]]`: rocks drawn from the Golombek–Rapp law over a rectangle.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RockFieldSpec {
    /// Prefix of the rocks' names (`<name>_rock<j>`); default `rock_field<i>`.
    #[serde(default)]
    pub name: Option<String>,
    /// Opposite corners `[[x0, y0], [x1, y1]]` of the region in the world (x, y) \[m\].
    pub region_m: [[f64; 2]; 2],
    /// Total rock abundance k: the fraction of the ground covered by all rocks, in (0, 1).
    pub rock_abundance: f64,
    /// Smallest diameter drawn \[m\].
    pub diameter_min_m: f64,
    /// Largest diameter drawn \[m\].
    pub diameter_max_m: f64,
    /// Seed of the generator.
    pub seed: u64,
    /// Coulomb friction coefficient between wheels and the rocks.
    pub friction_coefficient: f64,
    /// Height of a rock's top above the ground, as a fraction of its diameter, in (0, 1];
    /// default 0.5 (Golombek et al. 2003).
    #[serde(default)]
    pub height_fraction: Option<f64>,
    /// Height of the ground the rocks stand on \[m\]; default: the terrain's height under
    /// each rock (0 without a terrain).
    #[serde(default)]
    pub ground_height_m: Option<f64>,
}

/// One generated rock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rock {
    /// Centre in the world (x, y) \[m\].
    pub xy_m: [f64; 2],
    /// Diameter \[m\].
    pub diameter_m: f64,
}

/// A checked field, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct RockField {
    /// Lower corner \[m\].
    pub min_m: [f64; 2],
    /// Upper corner \[m\].
    pub max_m: [f64; 2],
    /// Rock abundance k.
    pub abundance: f64,
    /// Diameter range \[m\].
    pub diameter_m: [f64; 2],
    /// Generator seed.
    pub seed: u64,
}

/// q(k) of the Golombek–Rapp law \[1/m\].
pub fn q_of_k(k: f64) -> f64 {
    1.79 + 0.152 / k
}

/// F_k(D): the fraction of the ground covered by rocks of diameter ≥ `d_m`.
pub fn cumulative_area_fraction(k: f64, d_m: f64) -> f64 {
    k * (-q_of_k(k) * d_m).exp()
}

/// n(D): rocks per square metre per metre of diameter at `d_m`.
pub fn number_density(k: f64, d_m: f64) -> f64 {
    let q = q_of_k(k);
    k * q * (-q * d_m).exp() / (std::f64::consts::PI * d_m * d_m / 4.0)
}

impl RockField {
    /// Area of the region \[m²\].
    pub fn area_m2(&self) -> f64 {
        (self.max_m[0] - self.min_m[0]) * (self.max_m[1] - self.min_m[1])
    }

    /// Expected number of rocks with diameters in the field's range: `A ∫ n(D) dD`
    /// (composite Simpson).
    pub fn expected_count(&self) -> f64 {
        let [a, b] = self.diameter_m;
        let h = (b - a) / SIMPSON_INTERVALS as f64;
        let f = |d: f64| number_density(self.abundance, d);
        let inner: f64 = (1..SIMPSON_INTERVALS)
            .map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        self.area_m2() * h / 3.0 * (f(a) + f(b) + inner)
    }

    /// The field's rocks, in the order drawn.
    pub fn rocks(&self) -> Vec<Rock> {
        let n = self.expected_count().round() as usize;
        let mut rng = SplitMix64::new(self.seed);
        let q = q_of_k(self.abundance);
        let [d_min, d_max] = self.diameter_m;
        (0..n)
            .map(|_| {
                let diameter_m = loop {
                    // 1/D uniform on [1/D_max, 1/D_min]: the proposal density ∝ 1/D².
                    let inv = 1.0 / d_max + rng.unit() * (1.0 / d_min - 1.0 / d_max);
                    let d = (1.0 / inv).clamp(d_min, d_max);
                    if rng.unit() < (-q * (d - d_min)).exp() {
                        break d;
                    }
                };
                let x = self.min_m[0] + rng.unit() * (self.max_m[0] - self.min_m[0]);
                let y = self.min_m[1] + rng.unit() * (self.max_m[1] - self.min_m[1]);
                Rock {
                    xy_m: [x, y],
                    diameter_m,
                }
            })
            .collect()
    }
}

impl RockFieldSpec {
    /// The rocks' name prefix: `name`, or `rock_field<i>`.
    pub fn label(&self, i: usize) -> String {
        self.name
            .clone()
            .unwrap_or_else(|| format!("rock_field{i}"))
    }

    /// Checks every key under `path`.
    pub fn field(&self, path: &str) -> Result<RockField, ContactError> {
        let mut corner = [[0.0; 2]; 2];
        for (c, p) in self.region_m.iter().enumerate() {
            for (a, v) in p.iter().enumerate() {
                if !v.is_finite() {
                    return Err(ContactError::invalid(
                        format!("{path}.region_m[{c}][{a}]"),
                        format!("must be finite, got {v}"),
                    ));
                }
                corner[c][a] = *v;
            }
        }
        let [p0, p1] = corner;
        let min_m = [p0[0].min(p1[0]), p0[1].min(p1[1])];
        let max_m = [p0[0].max(p1[0]), p0[1].max(p1[1])];
        if !(max_m[0] > min_m[0] && max_m[1] > min_m[1]) {
            return Err(ContactError::invalid(
                format!("{path}.region_m"),
                format!("the corners {:?} and {:?} span no area", p0, p1),
            ));
        }
        let k = self.rock_abundance;
        if !(k.is_finite() && k > 0.0 && k < 1.0) {
            return Err(ContactError::invalid(
                format!("{path}.rock_abundance"),
                format!("must be in (0, 1) (the fraction of ground covered), got {k}"),
            ));
        }
        let d_min = positive(&format!("{path}.diameter_min_m"), self.diameter_min_m)?;
        let d_max = positive(&format!("{path}.diameter_max_m"), self.diameter_max_m)?;
        if d_max <= d_min {
            return Err(ContactError::invalid(
                format!("{path}.diameter_max_m"),
                format!("must be > diameter_min_m = {d_min}, got {d_max}"),
            ));
        }
        non_negative(
            &format!("{path}.friction_coefficient"),
            self.friction_coefficient,
        )?;
        let f = self.height_fraction();
        if !(f.is_finite() && f > 0.0 && f <= 1.0) {
            return Err(ContactError::invalid(
                format!("{path}.height_fraction"),
                format!("must be in (0, 1], got {f}"),
            ));
        }
        let g = self.ground_height_m.unwrap_or(0.0);
        if !g.is_finite() {
            return Err(ContactError::invalid(
                format!("{path}.ground_height_m"),
                format!("must be finite, got {g}"),
            ));
        }
        let field = RockField {
            min_m,
            max_m,
            abundance: k,
            diameter_m: [d_min, d_max],
            seed: self.seed,
        };
        let n = field.expected_count().round();
        if n > MAX_ROCKS_PER_FIELD as f64 {
            return Err(ContactError::invalid(
                format!("{path}.region_m"),
                format!(
                    "the field would hold {n} rocks, more than {MAX_ROCKS_PER_FIELD}: use a smaller \
                     region, a larger diameter_min_m or a lower rock_abundance"
                ),
            ));
        }
        Ok(field)
    }

    fn height_fraction(&self) -> f64 {
        self.height_fraction.unwrap_or(0.5)
    }

    /// The field's rocks as obstacles named `<label>_rock<j>`, standing on `terrain` where
    /// `ground_height_m` is not written.
    fn obstacles(
        &self,
        path: &str,
        i: usize,
        terrain: Option<&EnvironmentSurface>,
    ) -> Result<Vec<ObstacleContactSpec>, ContactError> {
        let field = self.field(path)?;
        let label = self.label(i);
        let f = self.height_fraction();
        let ground_m = |j: usize, [x, y]: [f64; 2]| match (self.ground_height_m, terrain) {
            (Some(g), _) => Ok(g),
            (None, Some(t)) => t.terrain_height_m(x, y).map_err(|e| {
                ContactError::invalid(
                    format!("{path}.region_m"),
                    format!(
                        "rock {j} at (x, y) = ({x}, {y}) m has no terrain under it ({e}): keep \
                         the region inside the terrain or write ground_height_m"
                    ),
                )
            }),
            (None, None) => Ok(0.0),
        };
        field
            .rocks()
            .into_iter()
            .enumerate()
            .map(|(j, r)| {
                let ground = ground_m(j, r.xy_m)?;
                Ok(ObstacleContactSpec {
                    name: Some(format!("{label}_rock{j}")),
                    shape: ObstacleShapeSpec::Sphere {
                        radius_m: r.diameter_m / 2.0,
                    },
                    // The top at ground + f·D puts the centre at ground + (f − ½)·D.
                    position_m: [r.xy_m[0], r.xy_m[1], ground + (f - 0.5) * r.diameter_m],
                    rpy_deg: [0.0; 3],
                    friction_coefficient: self.friction_coefficient,
                })
            })
            .collect()
    }
}

impl ContactSection {
    /// The section with every rock field drawn and appended to `obstacles` (after the ones
    /// written), and `rock_fields` emptied; errors name `rock_fields[i].<key>`. A field without
    /// `ground_height_m` stands on the terrain, built here from its spec (DEM paths resolved
    /// against `base_dir`) only when such a field and a terrain exist.
    pub fn with_rock_fields_expanded(
        mut self,
        base_dir: &Path,
    ) -> Result<ContactSection, ContactError> {
        let fields = std::mem::take(&mut self.rock_fields);
        let on_terrain = fields.iter().any(|f| f.ground_height_m.is_none());
        let terrain = match &self.terrain {
            Some(t) if on_terrain => {
                Some(
                    t.build("terrain", base_dir)
                        .map_err(|e| match geometry_error(e) {
                            invalid @ ContactError::Invalid { .. } => invalid,
                            other => ContactError::invalid("terrain", other.to_string()),
                        })?,
                )
            }
            _ => None,
        };
        for (i, f) in fields.iter().enumerate() {
            let path = format!("rock_fields[{i}]");
            roverdyn_io::names::check_name(&f.label(i), roverdyn_io::names::Dots::Forbidden)
                .map_err(|reason| ContactError::invalid(format!("{path}.name"), reason))?;
            self.obstacles
                .extend(f.obstacles(&path, i, terrain.as_ref())?);
        }
        Ok(self)
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a 64-bit state advanced by the golden-ratio
/// increment and mixed by two xor-shift-multiplies.
struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on [0, 1): the top 53 bits as a double's mantissa.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(k: f64, d: [f64; 2], side_m: f64, seed: u64) -> RockField {
        RockField {
            min_m: [0.0, 0.0],
            max_m: [side_m, side_m],
            abundance: k,
            diameter_m: d,
            seed,
        }
    }

    #[test]
    fn splitmix64_matches_the_reference_sequence() {
        // The first outputs of Vigna's splitmix64.c seeded with 0 (a published check value of
        // the algorithm, e.g. in the xoshiro reference seeding).
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn the_size_density_integrates_back_to_the_area_law() {
        // ∫_D^Dmax (πD²/4) n(D) dD must equal F_k(D) − F_k(Dmax): the derivation checked by a
        // second algorithm (Simpson on the area-weighted density). Simpson with 2000 intervals
        // on this smooth integrand is good to ~1e-12 relative.
        let k = 0.08;
        let (a, b) = (0.1, 1.0);
        let n = 2000;
        let h = (b - a) / n as f64;
        let g = |d: f64| std::f64::consts::PI * d * d / 4.0 * number_density(k, d);
        let s: f64 = (1..n)
            .map(|i| g(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        let area = h / 3.0 * (g(a) + g(b) + s);
        let want = cumulative_area_fraction(k, a) - cumulative_area_fraction(k, b);
        assert!((area - want).abs() < 1e-10 * want, "{area} vs {want}");
    }

    #[test]
    fn sampled_area_fractions_follow_golombek_rapp() {
        // A 200 m × 200 m region at k = 0.1 (a typical Viking-lander abundance) with
        // 0.1 m ≤ D ≤ 2 m holds about 6000 rocks. The observed fraction of the area covered by
        // rocks ≥ D is a sum of rock areas; its standard error is √(Σ aᵢ²)/A (the rocks are
        // independent), and the check allows 4 standard errors (a false alarm about once in
        // 16 000 for a normal sum), for each of a few D. The law truncated at D_max is
        // k (e^{−qD} − e^{−q D_max}).
        let k = 0.1;
        let f = field(k, [0.1, 2.0], 200.0, 7);
        let rocks = f.rocks();
        assert!(rocks.len() > 3000, "{}", rocks.len());
        let area = f.area_m2();
        for d in [0.1, 0.2, 0.4, 0.8, 1.2] {
            let sizes: Vec<f64> = rocks
                .iter()
                .filter(|r| r.diameter_m >= d)
                .map(|r| std::f64::consts::PI * r.diameter_m.powi(2) / 4.0)
                .collect();
            let observed = sizes.iter().sum::<f64>() / area;
            let se = sizes.iter().map(|a| a * a).sum::<f64>().sqrt() / area;
            let want = cumulative_area_fraction(k, d) - cumulative_area_fraction(k, 2.0);
            assert!(
                (observed - want).abs() < 4.0 * se,
                "D = {d}: observed {observed}, law {want}, standard error {se}"
            );
        }
    }

    #[test]
    fn rocks_lie_in_the_region_and_the_diameter_range() {
        let f = field(0.2, [0.05, 0.5], 20.0, 3);
        for r in f.rocks() {
            assert!((0.05..=0.5).contains(&r.diameter_m));
            assert!((0.0..20.0).contains(&r.xy_m[0]) && (0.0..20.0).contains(&r.xy_m[1]));
        }
    }

    #[test]
    fn a_section_s_fields_become_named_obstacles_standing_on_the_ground() {
        let section: ContactSection = toml::from_str(
            r#"
            [[obstacles]]
            shape = { kind = "sphere", radius_m = 0.1 }
            position_m = [0.0, 0.0, 0.0]
            friction_coefficient = 0.5

            [[rock_fields]]
            region_m = [[0.0, 0.0], [6.0, 4.0]]
            rock_abundance = 0.1
            diameter_min_m = 0.1
            diameter_max_m = 0.5
            seed = 5
            friction_coefficient = 0.7
            height_fraction = 0.4
            ground_height_m = -0.2
            "#,
        )
        .unwrap();
        let field = section.rock_fields[0].field("rock_fields[0]").unwrap();
        let rocks = field.rocks();
        let expanded = section.with_rock_fields_expanded(Path::new(".")).unwrap();
        assert!(expanded.rock_fields.is_empty());
        // The written obstacle first, then one per rock, in the order drawn.
        assert_eq!(expanded.obstacles.len(), 1 + rocks.len());
        assert_eq!(rocks.len(), field.expected_count().round() as usize);
        for (j, (o, r)) in expanded.obstacles[1..].iter().zip(&rocks).enumerate() {
            assert_eq!(
                o.name.as_deref(),
                Some(format!("rock_field0_rock{j}").as_str())
            );
            assert_eq!(o.friction_coefficient, 0.7);
            let ObstacleShapeSpec::Sphere { radius_m } = o.shape else {
                panic!("a rock is a sphere")
            };
            assert_eq!(radius_m, r.diameter_m / 2.0);
            // Its top stands 0.4 D above the ground at −0.2 m.
            let top = o.position_m[2] + radius_m;
            assert!((top - (-0.2 + 0.4 * r.diameter_m)).abs() < 1e-15);
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_field_and_another_seed_another() {
        let a = field(0.1, [0.1, 1.0], 30.0, 11).rocks();
        let b = field(0.1, [0.1, 1.0], 30.0, 11).rocks();
        let c = field(0.1, [0.1, 1.0], 30.0, 12).rocks();
        assert_eq!(a, b);
        assert_eq!(a.len(), c.len());
        assert_ne!(a, c);
    }
}
