//! Static descriptions: what is landing (vehicle) and how (scenario), as the
//! user writes them in TOML, checked once on the way in.

pub mod campaign;
pub mod field;
pub mod scenario;
pub mod vehicle;

pub use campaign::{Campaign, Distribution, Draw, LoadedCampaign};
pub use scenario::{Scenario, SimSettings, Surface, VelocityFrame};
pub use vehicle::{Body, Footpad, Gear, GroundModel, GroundSettings, Leg, Vehicle};

use crate::error::{Error, Origin};
use serde::de::DeserializeOwned;
use std::path::Path;

/// A shipped TOML file, embedded in the binary so that names work from any
/// directory.
pub(crate) struct Shipped {
    pub name: &'static str,
    pub file: &'static str,
    pub text: &'static str,
}

/// Parse TOML strictly: unknown keys and wrong types are errors that name
/// the key and the line.
pub(crate) fn parse_toml<T: DeserializeOwned>(text: &str, origin: &Origin) -> Result<T, Error> {
    toml::from_str(text).map_err(|e| Error::Parse {
        origin: origin.clone(),
        message: e.to_string().trim_end().replace('\n', "\n  "),
    })
}

/// Find `spec` among the shipped files (by name, case-insensitively), or
/// read it as a path.
pub(crate) fn resolve(
    spec: &str,
    shipped: &[Shipped],
    what: &str,
) -> Result<(String, Origin), Error> {
    if let Some(s) = shipped.iter().find(|s| s.name.eq_ignore_ascii_case(spec)) {
        return Ok((s.text.to_string(), Origin::File(s.file.to_string())));
    }
    let path = Path::new(spec);
    match std::fs::read_to_string(path) {
        Ok(text) => Ok((text, Origin::File(spec.to_string()))),
        Err(source) if source.kind() == std::io::ErrorKind::NotFound => {
            let names: Vec<&str> = shipped.iter().map(|s| s.name).collect();
            Err(Error::Usage(format!(
                "no {what} named `{spec}` and no file at that path; shipped {what}s: {} (or give a path to a TOML file)",
                names.join(", ")
            )))
        }
        Err(source) => Err(Error::Read {
            path: path.to_path_buf(),
            source,
        }),
    }
}
