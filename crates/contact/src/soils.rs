//! The soils a `[contact]` section can name: the built-in database plus its `[[contact.soils]]`.

use crate::error::ContactError;
use crate::section::SoilRef;
use roverdyn_terramechanics::{Soil, SoilDatabase, SoilSpec};
use std::collections::BTreeMap;

/// The soils a section can name: the built-in database plus `[[contact.soils]]`.
pub(crate) struct Soils {
    db: SoilDatabase,
    user: BTreeMap<String, Soil>,
}

impl Soils {
    pub(crate) fn new(specs: &[SoilSpec]) -> Result<Self, ContactError> {
        let db = SoilDatabase::built_in().map_err(|source| ContactError::Terra {
            context: "built-in soil database".into(),
            source,
        })?;
        let mut user = BTreeMap::new();
        for (i, s) in specs.iter().enumerate() {
            let path = format!("soils[{i}]");
            let soil = s.to_soil(&path).map_err(|source| ContactError::Terra {
                context: path.clone(),
                source,
            })?;
            roverdyn_io::names::check_name(&soil.name, roverdyn_io::names::Dots::Allowed)
                .map_err(|reason| ContactError::invalid(format!("{path}.name"), reason))?;
            if db.get(&soil.name).is_ok() || user.contains_key(&soil.name) {
                return Err(ContactError::invalid(
                    format!("{path}.name"),
                    format!("soil `{}` is already defined", soil.name),
                ));
            }
            user.insert(soil.name.clone(), soil);
        }
        Ok(Self { db, user })
    }

    pub(crate) fn resolve(&self, path: &str, r: &SoilRef) -> Result<Soil, ContactError> {
        match r {
            SoilRef::Inline(spec) => spec.to_soil(path).map_err(|source| ContactError::Terra {
                context: path.into(),
                source,
            }),
            SoilRef::Name(name) => {
                if let Some(s) = self.user.get(name) {
                    return Ok(s.clone());
                }
                self.db.get(name).cloned().map_err(|_| {
                    let mut known = self.db.names();
                    known.extend(self.user.keys().cloned());
                    known.sort();
                    ContactError::invalid(
                        path,
                        format!("unknown soil `{name}`; known soils: {}", known.join(", ")),
                    )
                })
            }
        }
    }
}
