//! Uneven ground, as a scenario describes it: a heightfield read from its
//! own file, and rocks set on the ground (`[terrain]`, 3D model).
//!
//! The heightfield format (`*.heights.toml`, the shipped ones are under
//! `scenarios/terrain/`):
//!
//! ```toml
//! spacing_m = 0.25            # grid spacing, the same along x and y
//! origin_m = [-8.0, -8.0]     # (x, y) of heights_m[0][0]; default: the grid centred on 0
//! heights_m = [               # one row per y (from origin y upward), one column per x
//!   [0.0, 0.0, 0.1],
//!   [0.0, 0.1, 0.2],
//! ]
//! ```
//!
//! x and y are the scenario's ground axes: x toward leg 0's azimuth, the
//! vehicle's centre above (0, 0) at touchdown. Between grid points the
//! ground is two flat triangles per cell (parry3d's `HeightField`).

use super::parse_toml;
use crate::error::{Error, Origin};
use crate::field::{Bound, Field, conflict};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;

/// "1 row", "3 rows".
fn count(n: usize, what: &str) -> String {
    format!("{n} {what}{}", if n == 1 { "" } else { "s" })
}

/// An (x, y) pair, exactly two numbers: serde's fixed-size array would take
/// the first two of three and drop the rest unsaid.
fn two_numbers<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    let v: Vec<f64> = Vec::deserialize(d)?;
    <[f64; 2]>::try_from(v.as_slice()).map(Some).map_err(|_| {
        serde::de::Error::custom(format!(
            "origin_m has {}; allowed: two, the (x, y) of heights_m[0][0] (m)",
            count(v.len(), "number")
        ))
    })
}

pub const ROCK_X: Field = Field::new("terrain.rock.x_m", "", "m")
    .min(Bound::Closed(-1e4))
    .max(Bound::Closed(1e4));
pub const ROCK_Y: Field = ROCK_X.keyed("terrain.rock.y_m");
pub const ROCK_RADIUS: Field = Field::new("terrain.rock.radius_m", "", "m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(100.0));
pub const ROCK_HEIGHT: Field = Field::new("terrain.rock.height_m", "", "m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(100.0));
pub const SPACING: Field = Field::new("spacing_m", "", "m")
    .min(Bound::Closed(1e-3))
    .max(Bound::Closed(1e3));
pub const HEIGHT: Field = Field::new("heights_m", "", "m")
    .min(Bound::Closed(-1e4))
    .max(Bound::Closed(1e4));
pub const ORIGIN: Field = Field::new("origin_m", "", "m")
    .min(Bound::Closed(-1e5))
    .max(Bound::Closed(1e5));

/// The most grid points a heightfield may have along one side.
pub const MAX_SIDE: usize = 4096;

/// `[terrain]` in a scenario.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Terrain {
    /// A heightfield file; a relative path is taken from the scenario
    /// file's folder. Without one the ground is the scenario's plane
    /// (flat, or `slope_deg`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heightfield: Option<String>,
    /// Rocks on the ground (`[[terrain.rock]]`).
    #[serde(default, rename = "rock", skip_serializing_if = "Vec::is_empty")]
    pub rocks: Vec<Rock>,
    /// The heightfield file, read once ([`Terrain::read`]): every landing
    /// of an envelope or a campaign shares it.
    #[serde(skip)]
    pub grid: Option<Arc<Heightfield>>,
}

/// A rock: a spherical cap standing on the ground, its base a circle of
/// `radius_m` centred at (`x_m`, `y_m`), its top `height_m` above the
/// ground there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rock {
    pub x_m: f64,
    pub y_m: f64,
    pub radius_m: f64,
    pub height_m: f64,
}

impl Terrain {
    pub fn is_empty(&self) -> bool {
        self.heightfield.is_none() && self.rocks.is_empty()
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), Error> {
        for (i, r) in self.rocks.iter().enumerate() {
            for (field, v) in [
                (ROCK_X, r.x_m),
                (ROCK_Y, r.y_m),
                (ROCK_RADIUS, r.radius_m),
                (ROCK_HEIGHT, r.height_m),
            ] {
                field.check(v, origin).map_err(|mut e| {
                    e.field = e.field.replace("rock.", &format!("rock[{i}]."));
                    e
                })?;
            }
        }
        Ok(())
    }

    /// Read the heightfield file, unless it has been.
    pub fn read(&mut self) -> Result<(), Error> {
        if let (Some(path), None) = (&self.heightfield, &self.grid) {
            self.grid = Some(Arc::new(Heightfield::load(path)?));
        }
        Ok(())
    }

    /// The heightfield, read now if it has not been.
    pub fn heightfield(&self) -> Result<Option<Arc<Heightfield>>, Error> {
        match (&self.heightfield, &self.grid) {
            (_, Some(grid)) => Ok(Some(grid.clone())),
            (Some(path), None) => Ok(Some(Arc::new(Heightfield::load(path)?))),
            (None, None) => Ok(None),
        }
    }

    /// Take a relative heightfield path from `scenario`'s folder, so that
    /// the scenario reads the same from any working directory.
    pub(crate) fn anchor(&mut self, scenario: &Origin) {
        let (Some(path), Origin::File(file)) = (&mut self.heightfield, scenario) else {
            return;
        };
        let dir = Path::new(file).parent().unwrap_or(Path::new(""));
        if Path::new(path).is_relative() && !dir.as_os_str().is_empty() {
            *path = dir.join(&*path).to_string_lossy().into_owned();
        }
    }
}

/// Where a path is looked for: its absolute form, for a message.
pub(crate) fn looked_for(path: &str) -> String {
    std::path::absolute(path).map_or_else(|_| path.to_string(), |p| p.display().to_string())
}

/// A heightfield file, read and checked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Heightfield {
    pub spacing_m: f64,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "two_numbers"
    )]
    pub origin_m: Option<[f64; 2]>,
    pub heights_m: Vec<Vec<f64>>,
}

impl Heightfield {
    pub fn load(path: &str) -> Result<Heightfield, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| {
            if source.kind() == std::io::ErrorKind::NotFound {
                Error::Usage(format!(
                    "terrain.heightfield = \"{path}\": no such file (looked for at {}; a \
                     scenario file's relative path is taken from its folder)",
                    looked_for(path)
                ))
            } else {
                Error::Read {
                    path: path.into(),
                    source,
                }
            }
        })?;
        Heightfield::check_room(&text, path)?;
        Heightfield::from_toml(&text, &Origin::File(path.to_string()))
    }

    /// Refuse a heights file whose parse would not fit: TOML's parser holds
    /// each number with its place in the file, about 260 B of memory and
    /// up to 350 B of address space a height (measured on 1024 x 1024
    /// grids: 265 MB resident, 413-500 MB mapped of which 150 MB the
    /// program's own; a 4096 x 4096 grid took 4.2 GB, and aborted under
    /// `ulimit -v 3000000`).
    fn check_room(text: &str, path: &str) -> Result<(), Error> {
        const RESIDENT_PER_HEIGHT: f64 = 300.0;
        const MAPPED_PER_HEIGHT: f64 = 100.0;
        const PROGRAM_MAPPED: f64 = 150e6;
        // One comma between two heights and one after each row but the
        // last: one fewer than the heights (a trailing comma counts one more).
        let heights = (text.bytes().filter(|&b| b == b',').count() + 1) as f64;
        crate::memory::room_for(
            heights * RESIDENT_PER_HEIGHT,
            heights * (RESIDENT_PER_HEIGHT + MAPPED_PER_HEIGHT),
            PROGRAM_MAPPED,
        )
        .map_err(|why| {
            Error::Usage(format!(
                "terrain.heightfield = \"{path}\": its {} heights take about {} of memory \
                     to read (TOML's parser holds each with its place in the file), and {why}: \
                     a coarser grid (a larger spacing_m over the same ground) or a smaller one",
                heights,
                crate::memory::bytes(heights * RESIDENT_PER_HEIGHT)
            ))
        })
    }

    pub fn from_toml(text: &str, origin: &Origin) -> Result<Heightfield, Error> {
        let h: Heightfield = parse_toml(text, origin)?;
        h.validate(origin)?;
        Ok(h)
    }

    /// Points along x (columns) and y (rows).
    pub fn size(&self) -> (usize, usize) {
        (
            self.heights_m.first().map_or(0, Vec::len),
            self.heights_m.len(),
        )
    }

    /// (x, y) of the first grid point (m).
    pub fn origin(&self) -> [f64; 2] {
        let (nx, ny) = self.size();
        self.origin_m.unwrap_or([
            -0.5 * (nx - 1) as f64 * self.spacing_m,
            -0.5 * (ny - 1) as f64 * self.spacing_m,
        ])
    }

    /// The grid's extent: x from, x to, y from, y to (m).
    pub fn extent(&self) -> [f64; 4] {
        let (nx, ny) = self.size();
        let [x0, y0] = self.origin();
        [
            x0,
            x0 + (nx - 1) as f64 * self.spacing_m,
            y0,
            y0 + (ny - 1) as f64 * self.spacing_m,
        ]
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), Error> {
        SPACING.check(self.spacing_m, origin)?;
        for v in self.origin_m.iter().flatten() {
            ORIGIN.check(*v, origin)?;
        }
        let (nx, ny) = self.size();
        let sides = format!("2 to {MAX_SIDE} rows of 2 to {MAX_SIDE} heights each");
        if !(2..=MAX_SIDE).contains(&nx) || !(2..=MAX_SIDE).contains(&ny) {
            return Err(conflict(
                origin,
                HEIGHT.key,
                &format!(
                    "has {}, the first of {}",
                    count(ny, "row"),
                    count(nx, "height")
                ),
                &sides,
            )
            .into());
        }
        for (row, heights) in self.heights_m.iter().enumerate() {
            if heights.len() != nx {
                return Err(conflict(
                    origin,
                    &format!("heights_m[{row}]"),
                    &format!("has {}, the first row {nx}", count(heights.len(), "height")),
                    "every row as long as the first",
                )
                .into());
            }
            for (col, &v) in heights.iter().enumerate() {
                HEIGHT.check(v, origin).map_err(|mut e| {
                    e.field = format!("heights_m[{row}][{col}]");
                    e
                })?;
            }
        }
        Ok(())
    }
}
