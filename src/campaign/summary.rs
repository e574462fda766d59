//! What a campaign says: for each law, the spread of the peak leg loads,
//! strokes and decelerations over its landings, and how often a strut
//! bottomed out or the vehicle tipped over.

use super::LandingRow;
use crate::damper::DamperKind;
use crate::description::EngineKind;
use crate::model::ModelKind;
use crate::model::three_d::stability::Outcome;
use serde::Serialize;

/// The spread of one figure over a campaign's landings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    pub mean: f64,
    pub p50: f64,
    pub p90: f64,
    pub p99: f64,
    pub max: f64,
}

impl Spread {
    /// Percentiles by linear interpolation between order statistics
    /// (numpy's default), so p50 of [1, 2, 3, 4] is 2.5.
    pub fn of(mut values: Vec<f64>) -> Spread {
        assert!(!values.is_empty(), "a spread needs values");
        values.sort_by(f64::total_cmp);
        let at = |p: f64| {
            let h = (values.len() - 1) as f64 * p;
            let lo = h.floor() as usize;
            let hi = (lo + 1).min(values.len() - 1);
            values[lo] + (h - lo as f64) * (values[hi] - values[lo])
        };
        Spread {
            // Summed sorted: the mean depends on the values alone, not on
            // the order the rows came in.
            mean: values.iter().sum::<f64>() / values.len() as f64,
            p50: at(0.5),
            p90: at(0.9),
            p99: at(0.99),
            max: values[values.len() - 1],
        }
    }
}

/// One law's figures over the campaign.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DamperSummary {
    pub damper: DamperKind,
    /// Landings summarised: the law's rows that are landings.
    pub landings: usize,
    /// The samples whose landing under this law is not one (its rows say
    /// why): left out of the figures, unless every landing is one of them.
    pub not_landings: Vec<usize>,
    pub peak_spring_n: Spread,
    pub peak_total_n: Spread,
    pub max_stroke_m: Spread,
    pub peak_decel_g: Spread,
    /// Share of landings in which a strut bottomed out (none when the model
    /// cannot tell: a 1-DOF leg without a gear).
    pub p_bottomed_out: Option<f64>,
    /// Share of landings that tipped over (3D only).
    pub p_tipped_over: Option<f64>,
    /// Share of landings that ended upright (3D only; the rest tipping,
    /// tipped or still moving at the end of the run).
    pub p_upright: Option<f64>,
    /// Share of landings that settled within the run.
    pub p_settled: f64,
    /// The crush law: the spread of the most a strut crushed (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_crushed_m: Option<Spread>,
    /// A body with a nozzle: the spread of its least clearance (m), and
    /// the share of landings in which it met the ground.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_nozzle_clearance_m: Option<Spread>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p_nozzle_contact: Option<f64>,
    /// A cantilever gear: the spread of the most a secondary carried (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_secondary_n: Option<Spread>,
}

impl DamperSummary {
    /// The spreads with their names (SI units, as in the rows): the four
    /// every landing has, then those its law or body has.
    pub fn figures(&self) -> Vec<(&'static str, &Spread)> {
        let mut figures = vec![
            ("peak_spring_n", &self.peak_spring_n),
            ("peak_total_n", &self.peak_total_n),
            ("max_stroke_m", &self.max_stroke_m),
            ("peak_decel_g", &self.peak_decel_g),
        ];
        figures.extend(self.max_crushed_m.as_ref().map(|s| ("max_crushed_m", s)));
        figures.extend(
            self.min_nozzle_clearance_m
                .as_ref()
                .map(|s| ("min_nozzle_clearance_m", s)),
        );
        figures.extend(
            self.peak_secondary_n
                .as_ref()
                .map(|s| ("peak_secondary_n", s)),
        );
        figures
    }

    /// The figure named `name`, if this law's landings have it.
    pub fn figure(&self, name: &str) -> Option<&Spread> {
        self.figures()
            .into_iter()
            .find(|(n, _)| *n == name)
            .map(|(_, s)| s)
    }

    /// The probabilities with their names: the four every campaign has
    /// (empty where the model cannot tell), then the nozzle's.
    pub fn shares(&self) -> Vec<(&'static str, Option<f64>)> {
        let mut shares = vec![
            ("bottomed_out", self.p_bottomed_out),
            ("tipped_over", self.p_tipped_over),
            ("upright", self.p_upright),
            ("settled", Some(self.p_settled)),
        ];
        if self.p_nozzle_contact.is_some() {
            shares.push(("nozzle_contact", self.p_nozzle_contact));
        }
        shares
    }
}

/// The summary of a campaign (or of the shards merged so far).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampaignSummary {
    pub campaign: String,
    pub seed: u64,
    pub model: ModelKind,
    /// The engine that landed it (3D).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineKind>,
    /// Samples the campaign has.
    pub samples: usize,
    /// Samples in the rows summarised: all of them, or one shard's share.
    pub landed_samples: usize,
    pub dampers: Vec<DamperSummary>,
}

fn share(rows: &[&LandingRow], f: impl Fn(&LandingRow) -> Option<bool>) -> Option<f64> {
    let flags: Option<Vec<bool>> = rows.iter().map(|r| f(r)).collect();
    flags.map(|v| v.iter().filter(|&&b| b).count() as f64 / v.len() as f64)
}

/// Summarise `rows` (in sample order, as [`super::run`] and the merge give
/// them); `None` when there are none.
pub fn summarise(rows: &[LandingRow]) -> Option<CampaignSummary> {
    let first = rows.first()?;
    let mut kinds: Vec<DamperKind> = Vec::new();
    for r in rows {
        if !kinds.contains(&r.damper) {
            kinds.push(r.damper);
        }
    }
    let dampers = kinds
        .iter()
        .map(|&kind| {
            let all: Vec<&LandingRow> = rows.iter().filter(|r| r.damper == kind).collect();
            let not_landings: Vec<usize> = all
                .iter()
                .filter(|r| !r.is_landing())
                .map(|r| r.sample)
                .collect();
            let landed: Vec<&LandingRow> = all.iter().copied().filter(|r| r.is_landing()).collect();
            // A spread needs values: with no landing left, the figures are
            // of the failed ones, which `not_landings` then lists in full.
            let of = if landed.is_empty() { &all } else { &landed };
            let spread = |f: fn(&LandingRow) -> f64| Spread::of(of.iter().map(|r| f(r)).collect());
            // A figure only some landings have: its spread where all do.
            let some = |f: fn(&LandingRow) -> Option<f64>| {
                let values: Option<Vec<f64>> = of.iter().map(|r| f(r)).collect();
                values.filter(|v| !v.is_empty()).map(Spread::of)
            };
            DamperSummary {
                damper: kind,
                landings: landed.len(),
                not_landings,
                peak_spring_n: spread(|r| r.peak_spring_n),
                peak_total_n: spread(|r| r.peak_total_n),
                max_stroke_m: spread(|r| r.max_stroke_m),
                peak_decel_g: spread(|r| r.peak_decel_g),
                p_bottomed_out: share(of, |r| r.bottomed_out),
                p_tipped_over: share(of, |r| r.tipped_over),
                p_upright: share(of, |r| r.outcome.map(|o| o == Outcome::Upright)),
                p_settled: share(of, |r| Some(r.settle_s.is_some())).unwrap_or(0.0),
                max_crushed_m: some(|r| r.max_crushed_m),
                min_nozzle_clearance_m: some(|r| r.min_nozzle_clearance_m),
                p_nozzle_contact: share(of, |r| r.min_nozzle_clearance_m.map(|c| c <= 0.0)),
                peak_secondary_n: some(|r| r.peak_secondary_n),
            }
        })
        .collect();
    let mut landed: Vec<usize> = rows.iter().map(|r| r.sample).collect();
    landed.dedup();
    Some(CampaignSummary {
        campaign: first.campaign.clone(),
        seed: first.seed,
        model: first.model,
        engine: first.engine,
        samples: first.samples,
        landed_samples: landed.len(),
        dampers,
    })
}

impl CampaignSummary {
    /// Whether every landing of the campaign is one (none has problems).
    pub fn all_landed(&self) -> bool {
        self.dampers.iter().all(|d| d.not_landings.is_empty())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let s = Spread::of(vec![4.0, 1.0, 3.0, 2.0]);
        assert_eq!((s.p50, s.max, s.mean), (2.5, 4.0, 2.5));
        // h = 3 x 0.9 = 2.7: 3 + 0.7 x (4 - 3).
        assert!((s.p90 - 3.7).abs() < 1e-12);
        let one = Spread::of(vec![7.0]);
        assert_eq!((one.p50, one.p99, one.max), (7.0, 7.0, 7.0));
        let s = Spread::of((1..=101).map(f64::from).collect());
        assert_eq!((s.p50, s.p90, s.p99), (51.0, 91.0, 100.0));
    }
}
