//! Which time-series columns are contact points: every pair `<wheel>.<surface>` that wrote
//! `contact_x_m`, `_y_m`, `_z_m` and `normal_force_n` (and, when present, the environment's
//! force `env_force_*_n`, whose opposite is the force on the wheel), found by column name.

use serde::Serialize;

/// A contact pair's columns in the time series.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ContactColumns {
    /// The pair, `<wheel>.<surface>`.
    pub label: String,
    /// Columns of the contact point's world x, y, z [m].
    pub point: [usize; 3],
    /// Column of the normal force [N].
    pub normal_force: usize,
    /// Columns of the environment's force on its port, world axes [N], if written.
    pub env_force: Option<[usize; 3]>,
}

/// The contact pairs among `columns`, in column order.
pub fn contact_columns(columns: &[String]) -> Vec<ContactColumns> {
    let find = |name: String| columns.iter().position(|c| *c == name);
    columns
        .iter()
        .filter_map(|c| c.strip_suffix(".contact_x_m"))
        .filter_map(|label| {
            let col = |s: &str| find(format!("{label}.{s}"));
            let point = [
                col("contact_x_m")?,
                col("contact_y_m")?,
                col("contact_z_m")?,
            ];
            let env_force = (|| {
                Some([
                    col("env_force_x_n")?,
                    col("env_force_y_n")?,
                    col("env_force_z_n")?,
                ])
            })();
            Some(ContactColumns {
                label: label.to_string(),
                point,
                normal_force: col("normal_force_n")?,
                env_force,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_are_found_by_their_four_columns() {
        let cols: Vec<String> = [
            "t",
            "fl.terrain.normal_force_n",
            "fl.terrain.contact_x_m",
            "fl.terrain.contact_y_m",
            "fl.terrain.contact_z_m",
            "fr.rock.contact_x_m",
            "fr.rock.contact_y_m",
        ]
        .map(String::from)
        .to_vec();
        let found = contact_columns(&cols);
        // The rock pair lacks z and the normal force, so only the terrain pair is drawn.
        assert_eq!(
            found,
            vec![ContactColumns {
                label: "fl.terrain".into(),
                point: [2, 3, 4],
                normal_force: 1,
                env_force: None,
            }]
        );
    }
}
