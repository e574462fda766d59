//! The study's Table 2: the nine scenarios of Table 1, MR against passive.

use super::Comparison;
use crate::description::{Scenario, Vehicle};

/// One row of Table 2 as the study printed it: MR and passive peak spring
/// force (kN), peak total force (kN), maximum displacement (cm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrintedRow {
    pub id: &'static str,
    pub mr_spring_kn: f64,
    pub passive_spring_kn: f64,
    pub mr_total_kn: f64,
    pub passive_total_kn: f64,
    pub mr_disp_cm: f64,
    pub passive_disp_cm: f64,
}

impl PrintedRow {
    /// The six cells in the printed order (as [`TableRow::cells`]).
    pub fn cells(&self) -> [f64; 6] {
        [
            self.mr_spring_kn,
            self.passive_spring_kn,
            self.mr_total_kn,
            self.passive_total_kn,
            self.mr_disp_cm,
            self.passive_disp_cm,
        ]
    }
}

const fn row(id: &'static str, v: [f64; 6]) -> PrintedRow {
    PrintedRow {
        id,
        mr_spring_kn: v[0],
        passive_spring_kn: v[1],
        mr_total_kn: v[2],
        passive_total_kn: v[3],
        mr_disp_cm: v[4],
        passive_disp_cm: v[5],
    }
}

/// Table 2 as printed in the study (rounded to 0.1): the independent truth
/// that the 1-DOF model is held to.
pub const STUDY_TABLE_2: [PrintedRow; 9] = [
    row("S1", [49.7, 73.8, 66.6, 79.0, 39.4, 58.5]),
    row("S2", [55.1, 91.1, 128.2, 99.8, 43.6, 72.1]),
    row("S3", [80.5, 136.4, 256.3, 154.6, 63.7, 108.0]),
    row("S4", [56.1, 94.8, 134.7, 103.3, 40.2, 67.9]),
    row("S5", [52.2, 78.3, 105.6, 88.1, 60.9, 91.4]),
    row("S6", [55.0, 90.9, 127.7, 99.7, 43.6, 72.0]),
    row("S7", [54.8, 90.5, 126.2, 99.1, 43.4, 71.6]),
    row("S8", [82.5, 142.2, 265.3, 159.5, 59.1, 101.9]),
    row("S9", [101.1, 173.8, 347.0, 196.9, 72.5, 124.5]),
];

/// A computed row of Table 2.
#[derive(Debug, Clone, PartialEq)]
pub struct TableRow {
    pub scenario: Scenario,
    pub comparison: Comparison,
}

impl TableRow {
    /// This row's six cells in the study's units and order.
    pub fn cells(&self) -> [f64; 6] {
        let (mr, p) = (&self.comparison.mr, &self.comparison.passive);
        [
            mr.peak_spring_n() / 1e3,
            p.peak_spring_n() / 1e3,
            mr.peak_total_n() / 1e3,
            p.peak_total_n() / 1e3,
            mr.max_stroke_m() * 1e2,
            p.max_stroke_m() * 1e2,
        ]
    }

    /// The study's printed row for this scenario, if it is one of Table 1.
    pub fn printed(&self) -> Option<&'static PrintedRow> {
        STUDY_TABLE_2.iter().find(|r| r.id == self.scenario.id)
    }

    /// Largest difference from the printed row, in the printed units.
    pub fn max_deviation_from_study(&self) -> Option<f64> {
        self.printed().map(|p| {
            self.cells()
                .iter()
                .zip(p.cells())
                .map(|(c, p)| (c - p).abs())
                .fold(0.0, f64::max)
        })
    }
}

/// Table 2 for `scenarios` on `vehicle` (1-DOF).
pub fn table(vehicle: &Vehicle, scenarios: &[Scenario]) -> Vec<TableRow> {
    scenarios
        .iter()
        .map(|s| TableRow {
            scenario: s.clone(),
            comparison: Comparison::one_dof(vehicle, s),
        })
        .collect()
}
