//! Static descriptions: what is landing (vehicle) and how (scenario), as the
//! user writes them in TOML, checked once on the way in.

pub mod campaign;
pub mod envelope;
pub mod ground;
pub mod inputs;
pub mod linkage;
pub mod scenario;
pub mod terrain;
pub mod vehicle;

pub use campaign::{Campaign, Distribution, Draw, LoadedCampaign};
pub use scenario::{Scenario, SimSettings, Surface, VelocityFrame};

pub use ground::{GroundModel, GroundSpec};
pub use vehicle::{Body, Footpad, Gear, GearSpec, Leg, Vehicle};

use crate::error::{Error, Origin};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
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
        message: parse_message(text, &e),
    })
}

/// The longest line of a parse message quoted back whole; a longer one (a
/// 50 MB one-line file) is shown as an excerpt around the error.
const QUOTE_LIMIT: usize = 160;

/// The parser's message, indented under the origin, with long source lines
/// cut to an excerpt around the place the parser points at.
fn parse_message(text: &str, e: &toml::de::Error) -> String {
    let full = e.to_string();
    if full.lines().all(|l| l.chars().count() <= QUOTE_LIMIT) {
        return full.trim_end().replace('\n', "\n  ");
    }
    let what = shorten_quotes(e.message().trim_end(), QUOTE_LIMIT / 4);
    let Some(span) = e.span().filter(|s| s.start <= text.len()) else {
        return what;
    };
    let start = span.start;
    let before = &text[..floor_boundary(text, start)];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    // Up to 40 characters either side of the error, on its line.
    let rest = &text[before.len()..];
    let line_rest = &rest[..rest.find('\n').unwrap_or(rest.len())];
    let lead: String = {
        let mut v: Vec<char> = before[line_start..].chars().rev().take(40).collect();
        v.reverse();
        v.into_iter().collect()
    };
    let trail: String = line_rest.chars().take(40).collect();
    let cut_front = lead.chars().count() < column - 1;
    let cut_back = trail.chars().count() < line_rest.chars().count();
    let excerpt = format!(
        "{}{lead}{trail}{}",
        if cut_front { "..." } else { "" },
        if cut_back { "..." } else { "" }
    );
    let caret = " ".repeat(lead.chars().count() + if cut_front { 3 } else { 0 });
    format!(
        "TOML parse error at line {line}, column {column} (the line is {} characters; an excerpt):\n    {excerpt}\n    {caret}^\n  {what}",
        before[line_start..].chars().count() + line_rest.chars().count()
    )
}

/// The parser's message with each quoted piece of the input (between
/// backticks or double quotes) longer than `limit` characters cut to its
/// start and a count of what was left out: the parser's own words, and
/// the list of names it expected, are kept whole.
fn shorten_quotes(s: &str, limit: usize) -> String {
    let mut out = String::with_capacity(s.len().min(4 * limit));
    let mut rest = s;
    while let Some(open) = rest.find(['`', '"']) {
        let quote = rest[open..].chars().next().expect("found a quote");
        out.push_str(&rest[..=open]);
        let inside = &rest[open + 1..];
        let Some(close) = inside.find(quote) else {
            rest = inside;
            break;
        };
        let quoted = &inside[..close];
        let n = quoted.chars().count();
        if n > limit {
            let head: String = quoted.chars().take(limit).collect();
            out.push_str(&format!("{head}... ({} more characters)", n - limit));
        } else {
            out.push_str(quoted);
        }
        out.push(quote);
        rest = &inside[close + 1..];
    }
    let n = rest.chars().count();
    if n > 4 * limit {
        let head: String = rest.chars().take(4 * limit).collect();
        out.push_str(&format!("{head}... ({} more characters)", n - 4 * limit));
    } else {
        out.push_str(rest);
    }
    out.replace('\n', "\n  ")
}

/// The largest char boundary of `s` at or below `i`.
fn floor_boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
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

/// The vehicle and scenario a study file (campaign, envelope) at `spec`
/// names: shipped ones by name, files beside the study file (beside the
/// working folder for a shipped study).
pub(crate) fn load_beside(
    spec: &str,
    shipped_study: bool,
    vehicle: &str,
    scenario: &str,
) -> Result<(Vehicle, Scenario), Error> {
    let base = match shipped_study {
        true => std::path::PathBuf::from("."),
        false => Path::new(spec)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default(),
    };
    let beside = |name: &str, mut shipped: Box<dyn Iterator<Item = &'static str>>| {
        if shipped.any(|s| s.eq_ignore_ascii_case(name)) {
            name.to_string()
        } else {
            base.join(name).to_string_lossy().into_owned()
        }
    };
    Ok((
        Vehicle::load(&beside(vehicle, Box::new(Vehicle::shipped_names())))?,
        Scenario::load(&beside(scenario, Box::new(Scenario::shipped_ids())))?,
    ))
}

/// A study's laws (campaign, envelope): the study's pair unless it names
/// its own.
pub(crate) fn default_dampers() -> Vec<crate::damper::DamperKind> {
    vec![
        crate::damper::DamperKind::Mr,
        crate::damper::DamperKind::Passive,
    ]
}

/// A study's `dampers` against its vehicle and model: the crush law needs
/// the vehicle's `[damper.crush]` and the 3D model.
pub(crate) fn check_dampers_on(
    dampers: &[crate::damper::DamperKind],
    vehicle: &Vehicle,
    three_d: bool,
    origin: &Origin,
) -> Result<(), crate::error::InputError> {
    use crate::field::conflict;
    for d in dampers.iter().filter(|d| !d.on_spring()) {
        if !three_d {
            return Err(conflict(
                origin,
                "dampers",
                &format!("has \"{d}\", which replaces the leg's spring: 3D only"),
                "model = \"3d\", or the laws on the leg's spring",
            ));
        }
        if vehicle.damper.crush.is_none() {
            return Err(conflict(
                origin,
                "dampers",
                &format!(
                    "has \"{d}\", and vehicle {} has no [damper.crush]",
                    vehicle.name
                ),
                "a vehicle with a [damper.crush] table, or the laws on the leg's spring",
            ));
        }
    }
    Ok(())
}

/// A study's `dampers`: one or more laws, each once.
pub(crate) fn check_dampers(
    dampers: &[crate::damper::DamperKind],
    origin: &Origin,
) -> Result<(), crate::error::InputError> {
    use crate::field::conflict;
    if dampers.is_empty() {
        let names: Vec<String> = crate::damper::DamperKind::ALL
            .iter()
            .map(|k| format!("\"{}\"", k.name()))
            .collect();
        return Err(conflict(
            origin,
            "dampers",
            "is empty",
            &format!("one or more of {}", names.join(", ")),
        ));
    }
    if let Some(d) = dampers
        .iter()
        .enumerate()
        .find_map(|(i, d)| dampers[..i].contains(d).then_some(d))
    {
        return Err(conflict(
            origin,
            "dampers",
            &format!("names \"{}\" twice", d.name()),
            "each law once",
        ));
    }
    Ok(())
}

/// Which engine steps the 3D model: Rapier (the default), or touchdown's
/// own reduced-coordinate step, its fast, exact cross-check.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum EngineKind {
    /// rapier3d-f64: the booster's bodies and prismatic joints, its
    /// collision pipeline for every contact of the vehicle with the ground.
    #[default]
    Rapier,
    /// touchdown's reduced coordinates: the body's six and a stroke per leg.
    Reduced,
}

impl EngineKind {
    pub const ALL: [EngineKind; 2] = [EngineKind::Rapier, EngineKind::Reduced];

    pub fn name(self) -> &'static str {
        match self {
            EngineKind::Rapier => "rapier",
            EngineKind::Reduced => "reduced",
        }
    }
}

impl std::fmt::Display for EngineKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Which model lands the vehicle.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum,
)]
pub enum ModelKind {
    /// The study's 1-DOF leg, RK4.
    #[default]
    #[value(name = "1dof")]
    #[serde(rename = "1dof")]
    OneDof,
    /// A rigid booster on N prismatic legs with contact and friction.
    #[value(name = "3d")]
    #[serde(rename = "3d")]
    ThreeD,
}

/// Its name, as on the command line and in JSON.
impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl ModelKind {
    /// The vehicle a command lands when none is named: the study's leg for
    /// the study's model, the booster in 3D.
    pub fn default_vehicle(self) -> &'static str {
        match self {
            ModelKind::OneDof => "study-leg",
            ModelKind::ThreeD => "booster",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            ModelKind::OneDof => "1dof",
            ModelKind::ThreeD => "3d",
        }
    }
}

/// What a run's rows were landed in, as 16 hex digits of SHA-256: the
/// `described` inputs (the campaign or envelope, the vehicle and the
/// scenario as resolved, flags' changes and engine in them) and the
/// heightfield's heights (not its path: an edited file is another
/// ground). Shards merge only with one setup's rows.
pub fn setup_digest(described: &impl serde::Serialize, scenario: &Scenario) -> String {
    use sha2::{Digest, Sha256};
    let mut hash = Sha256::new();
    hash.update(serde_json::to_vec(described).expect("loaded inputs serialise"));
    if let Some(grid) = &scenario.terrain.grid {
        for z in grid.heights_m.iter().flatten() {
            hash.update(z.to_bits().to_le_bytes());
        }
        hash.update(serde_json::to_vec(&(grid.spacing_m, grid.origin_m)).expect("numbers"));
    }
    hash.finalize()[..8]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}
