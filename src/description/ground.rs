//! `[ground]`: the ground a vehicle is meant for, as one model with only
//! that model's parameters (a soil's unloading ratio on a spring ground is
//! refused at load, not carried and ignored). The ground's stiffness is the
//! landing site's (the scenario's `surface` or `ground_stiffness_n_per_m`);
//! a scenario may also choose another model or friction, resolved here.

use super::scenario::Scenario;
use crate::error::{Error, Origin};
use crate::field::{Bound, Field};
use serde::{Deserialize, Serialize};

pub const MU: Field = Field::new("ground.mu", "--mu", "")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(10.0));
pub const GROUND_DAMPING: Field = Field::new("ground.damping_ratio", "", "fraction of critical")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(100.0));
pub const SOIL_UNLOADING_RATIO: Field = Field::new(
    "ground.soil_unloading_ratio",
    "--soil-unloading-ratio",
    "unloading over loading stiffness",
)
.min(Bound::Closed(1.0))
.max(Bound::Closed(100.0));

/// How the ground is modelled under the feet, by its name in `model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum GroundModel {
    /// The study's: ground stiffness folded into the strut (k_eff), rigid
    /// ground under the feet.
    Series,
    /// Each foot on its own ground spring (kg x penetration, never pulling),
    /// in series with the strut through the foot, with Coulomb friction.
    #[default]
    Contact,
    /// Each foot on soil that keeps energy: elastic-plastic, loading at
    /// kg, unloading `ground.soil_unloading_ratio` times stiffer, leaving a
    /// permanent set; damping and friction as `contact`.
    Soil,
}

impl GroundModel {
    pub fn name(self) -> &'static str {
        match self {
            GroundModel::Series => "series",
            GroundModel::Contact => "contact",
            GroundModel::Soil => "soil",
        }
    }
}

const DEFAULT_MU: f64 = 0.6;
const DEFAULT_DAMPING_RATIO: f64 = 1.5;
const DEFAULT_SOIL_UNLOADING_RATIO: f64 = 4.0;

fn default_mu() -> f64 {
    DEFAULT_MU
}
fn default_damping_ratio() -> f64 {
    DEFAULT_DAMPING_RATIO
}
fn default_soil_unloading_ratio() -> f64 {
    DEFAULT_SOIL_UNLOADING_RATIO
}

/// `model = "series"`: a rigid support under the feet, the site's
/// stiffness in series with the strut.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeriesSpec {
    /// Coulomb friction coefficient of foot on ground.
    #[serde(default = "default_mu")]
    pub mu: f64,
}

/// `model = "contact"`: each foot on its own damped ground spring.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    #[serde(default = "default_mu")]
    pub mu: f64,
    /// The ground's damping as a fraction of the critical damping of a
    /// foot on it, 2 sqrt(kg m_foot). Real soil is far from elastic; an
    /// undamped ground spring throws a light foot back up and a stiff one
    /// doubles the strut's touchdown rate.
    #[serde(default = "default_damping_ratio")]
    pub damping_ratio: f64,
}

/// `model = "soil"`: elastic-plastic soil, damped and with friction as
/// `contact`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoilSpec {
    #[serde(default = "default_mu")]
    pub mu: f64,
    #[serde(default = "default_damping_ratio")]
    pub damping_ratio: f64,
    /// Unloading stiffness over loading stiffness (the reload modulus over
    /// the first-load modulus of a plate-load test, Ev2/Ev1: about 2 to 3
    /// for compacted ground, 3 to 10 for loose soil).
    #[serde(default = "default_soil_unloading_ratio")]
    pub soil_unloading_ratio: f64,
}

/// `[ground]`: one ground model and its own parameters (`contact` when
/// the table names none).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "toml::Table", tag = "model", rename_all = "kebab-case")]
pub enum GroundSpec {
    Series(SeriesSpec),
    Contact(ContactSpec),
    Soil(SoilSpec),
}

impl Default for GroundSpec {
    fn default() -> Self {
        GroundSpec::Contact(ContactSpec {
            mu: DEFAULT_MU,
            damping_ratio: DEFAULT_DAMPING_RATIO,
        })
    }
}

/// The ground models, by their name in `[ground] model`.
const GROUND_MODELS: &str = "series, contact, soil";

impl TryFrom<toml::Table> for GroundSpec {
    type Error = String;
    fn try_from(mut table: toml::Table) -> Result<Self, String> {
        let model = match table.remove("model") {
            None => GroundModel::Contact,
            Some(toml::Value::String(m)) => match m.as_str() {
                "series" => GroundModel::Series,
                "contact" => GroundModel::Contact,
                "soil" => GroundModel::Soil,
                other => {
                    return Err(format!(
                        "ground.model = \"{other}\" is not a ground touchdown knows: one of \
                         {GROUND_MODELS}"
                    ));
                }
            },
            Some(v) => {
                return Err(format!(
                    "ground.model = {v} is not a name: one of {GROUND_MODELS}"
                ));
            }
        };
        // A key of another model's, named with the model it belongs to.
        for (key, owner) in [
            ("damping_ratio", "contact or soil"),
            ("soil_unloading_ratio", "soil"),
        ] {
            let owned = match model {
                GroundModel::Series => false,
                GroundModel::Contact => key == "damping_ratio",
                GroundModel::Soil => true,
            };
            if table.contains_key(key) && !owned {
                return Err(format!(
                    "ground.{key} is a {owner} ground's, and this ground is `{}`: set \
                     model = \"{}\" or leave {key} out",
                    model.name(),
                    if key == "damping_ratio" {
                        "contact"
                    } else {
                        "soil"
                    }
                ));
            }
        }
        let value = toml::Value::Table(table);
        let read = |e: toml::de::Error| {
            format!("in [ground] of model `{}`: {}", model.name(), e.message())
        };
        match model {
            GroundModel::Series => value.try_into().map(GroundSpec::Series),
            GroundModel::Contact => value.try_into().map(GroundSpec::Contact),
            GroundModel::Soil => value.try_into().map(GroundSpec::Soil),
        }
        .map_err(read)
    }
}

impl GroundSpec {
    pub fn model(&self) -> GroundModel {
        match self {
            GroundSpec::Series(_) => GroundModel::Series,
            GroundSpec::Contact(_) => GroundModel::Contact,
            GroundSpec::Soil(_) => GroundModel::Soil,
        }
    }

    /// Coulomb friction coefficient of foot on ground.
    pub fn mu(&self) -> f64 {
        match self {
            GroundSpec::Series(g) => g.mu,
            GroundSpec::Contact(g) => g.mu,
            GroundSpec::Soil(g) => g.mu,
        }
    }

    /// The ground's damping as a fraction of critical; none on the rigid
    /// support.
    pub fn damping_ratio(&self) -> Option<f64> {
        match self {
            GroundSpec::Series(_) => None,
            GroundSpec::Contact(g) => Some(g.damping_ratio),
            GroundSpec::Soil(g) => Some(g.damping_ratio),
        }
    }

    /// This ground under another model: friction and damping kept where
    /// both models have them, the other model's defaults for the rest.
    pub fn with_model(self, model: GroundModel) -> GroundSpec {
        let mu = self.mu();
        let damping_ratio = self.damping_ratio().unwrap_or(DEFAULT_DAMPING_RATIO);
        match (self, model) {
            (same, _) if same.model() == model => same,
            (_, GroundModel::Series) => GroundSpec::Series(SeriesSpec { mu }),
            (_, GroundModel::Contact) => GroundSpec::Contact(ContactSpec { mu, damping_ratio }),
            (_, GroundModel::Soil) => GroundSpec::Soil(SoilSpec {
                mu,
                damping_ratio,
                soil_unloading_ratio: DEFAULT_SOIL_UNLOADING_RATIO,
            }),
        }
    }

    /// This ground with friction `mu`.
    pub fn with_mu(mut self, value: f64) -> GroundSpec {
        match &mut self {
            GroundSpec::Series(g) => g.mu = value,
            GroundSpec::Contact(g) => g.mu = value,
            GroundSpec::Soil(g) => g.mu = value,
        }
        self
    }

    /// This ground damped at `ratio` of critical; the rigid support has no
    /// damping to set.
    pub fn with_damping_ratio(mut self, ratio: f64) -> GroundSpec {
        match &mut self {
            GroundSpec::Series(_) => {}
            GroundSpec::Contact(g) => g.damping_ratio = ratio,
            GroundSpec::Soil(g) => g.damping_ratio = ratio,
        }
        self
    }

    /// This ground as soil unloading `ratio` times stiffer than it loads.
    pub fn with_soil_unloading_ratio(self, ratio: f64) -> GroundSpec {
        match self.with_model(GroundModel::Soil) {
            GroundSpec::Soil(g) => GroundSpec::Soil(SoilSpec {
                soil_unloading_ratio: ratio,
                ..g
            }),
            _ => unreachable!("with_model(Soil) is soil"),
        }
    }

    /// The ground `scenario` lands on: this one, under the model and the
    /// friction the scenario names, where it names them.
    pub fn resolved(self, scenario: &Scenario) -> GroundSpec {
        let ground = self.with_model(scenario.ground_model.unwrap_or(self.model()));
        match scenario.mu {
            Some(mu) => ground.with_mu(mu),
            None => ground,
        }
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), Error> {
        MU.check(self.mu(), origin)?;
        if let Some(ratio) = self.damping_ratio() {
            GROUND_DAMPING.check(ratio, origin)?;
        }
        if let GroundSpec::Soil(g) = self {
            SOIL_UNLOADING_RATIO.check(g.soil_unloading_ratio, origin)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<GroundSpec, String> {
        #[derive(Deserialize)]
        struct File {
            ground: GroundSpec,
        }
        toml::from_str::<File>(text)
            .map(|f| f.ground)
            .map_err(|e| e.message().to_string())
    }

    #[test]
    fn each_model_reads_its_own_fields_and_the_defaults() {
        assert_eq!(read("[ground]").unwrap(), GroundSpec::default());
        assert_eq!(
            read("[ground]\nmodel = \"soil\"\nmu = 0.4\nsoil_unloading_ratio = 6.0").unwrap(),
            GroundSpec::Soil(SoilSpec {
                mu: 0.4,
                damping_ratio: 1.5,
                soil_unloading_ratio: 6.0
            })
        );
        assert_eq!(
            read("[ground]\nmodel = \"series\"").unwrap(),
            GroundSpec::Series(SeriesSpec { mu: 0.6 })
        );
    }

    #[test]
    fn another_models_field_is_refused_naming_its_model() {
        let e = read("[ground]\nmodel = \"contact\"\nsoil_unloading_ratio = 3.0").unwrap_err();
        assert!(
            e.contains("ground.soil_unloading_ratio is a soil ground's"),
            "{e}"
        );
        assert!(e.contains("set model = \"soil\""), "{e}");
        let e = read("[ground]\nmodel = \"series\"\ndamping_ratio = 1.0").unwrap_err();
        assert!(e.contains("this ground is `series`"), "{e}");
        let e = read("[ground]\nmodel = \"clay\"").unwrap_err();
        assert!(e.contains("one of series, contact, soil"), "{e}");
        let e = read("[ground]\nmu = 0.5\nfriction = 1").unwrap_err();
        assert!(
            e.contains("in [ground] of model `contact`") && e.contains("friction"),
            "{e}"
        );
    }

    #[test]
    fn a_ground_written_back_reads_as_itself() {
        for ground in [
            GroundSpec::default(),
            GroundSpec::default().with_model(GroundModel::Series),
            GroundSpec::default().with_soil_unloading_ratio(7.5),
        ] {
            let text = format!("[ground]\n{}", toml::to_string(&ground).unwrap());
            assert_eq!(read(&text).unwrap(), ground, "{text}");
        }
    }

    #[test]
    fn another_model_keeps_what_both_have() {
        let soil = GroundSpec::default()
            .with_mu(0.3)
            .with_soil_unloading_ratio(5.0);
        assert_eq!(soil.mu(), 0.3);
        assert_eq!(soil.damping_ratio(), Some(1.5));
        let series = soil.with_model(GroundModel::Series);
        assert_eq!(
            (series.model(), series.mu(), series.damping_ratio()),
            (GroundModel::Series, 0.3, None)
        );
        // Back to soil: the ratio is soil's default again, the friction kept.
        assert_eq!(
            series.with_model(GroundModel::Soil),
            GroundSpec::default()
                .with_mu(0.3)
                .with_model(GroundModel::Soil)
        );
    }
}
