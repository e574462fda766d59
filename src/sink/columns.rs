//! One column list per table: each column's terminal heading and unit, its
//! CSV key and its value, so the terminal table and the CSV rows of a
//! report are rendered from the same list (a figure added once shows in
//! both, or is marked as one sink's only).

use super::terminal::TextTable;
use crate::report::TableScenarioReport;
use serde::Serialize;

/// A cell's value: text, or a number the terminal rounds to `decimals`
/// (the CSV keeps every digit); a missing number is `-` on the terminal
/// and an empty field in the CSV.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Text(String),
    Number(usize, f64),
    Maybe(usize, Option<f64>),
}

/// As the CSV writes it: the text, or the number as serde writes an f64.
impl Serialize for Value {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Value::Text(t) => s.serialize_str(t),
            Value::Number(_, v) => s.serialize_f64(*v),
            Value::Maybe(_, v) => v.serialize(s),
        }
    }
}

impl Value {
    fn terminal(&self) -> String {
        match self {
            Value::Text(s) => s.clone(),
            Value::Number(d, v) | Value::Maybe(d, Some(v)) => format!("{v:.d$}"),
            Value::Maybe(_, None) => "-".into(),
        }
    }
}

/// One column: on the terminal as (heading, unit), in the CSV as its key;
/// either may be left out.
pub struct Column<R> {
    pub terminal: Option<(&'static str, &'static str)>,
    pub csv: Option<&'static str>,
    pub value: fn(&R) -> Value,
}

const fn both<R>(
    heading: &'static str,
    unit: &'static str,
    key: &'static str,
    value: fn(&R) -> Value,
) -> Column<R> {
    Column {
        terminal: Some((heading, unit)),
        csv: Some(key),
        value,
    }
}

const fn csv_only<R>(key: &'static str, value: fn(&R) -> Value) -> Column<R> {
    Column {
        terminal: None,
        csv: Some(key),
        value,
    }
}

/// The terminal table of `rows` under `columns`.
pub fn terminal<R>(columns: &[Column<R>], rows: &[R]) -> TextTable {
    let shown: Vec<&Column<R>> = columns.iter().filter(|c| c.terminal.is_some()).collect();
    let heads: Vec<(&str, &str)> = shown.iter().filter_map(|c| c.terminal).collect();
    let mut t = TextTable::new(&heads);
    for r in rows {
        t.row(shown.iter().map(|c| (c.value)(r).terminal()).collect());
    }
    t
}

/// The CSV of `rows` under `columns`: a header of keys, a record per row.
pub fn csv<R>(columns: &[Column<R>], rows: &[R]) -> String {
    let shown: Vec<&Column<R>> = columns.iter().filter(|c| c.csv.is_some()).collect();
    let mut w = ::csv::Writer::from_writer(Vec::new());
    w.write_record(shown.iter().filter_map(|c| c.csv))
        .expect("in-memory writer");
    for r in rows {
        let values: Vec<Value> = shown.iter().map(|c| (c.value)(r)).collect();
        w.serialize(values).expect("rows serialise");
    }
    String::from_utf8(w.into_inner().expect("in-memory writer")).expect("csv is UTF-8")
}

/// Table 2, a row per scenario: the terminal's reading of it and the CSV's
/// every figure.
pub const TABLE_2: [Column<TableScenarioReport>; 18] = [
    both("id", "", "id", |s| Value::Text(s.id.clone())),
    both("v", "m/s", "velocity_mps", |s| {
        Value::Number(1, s.velocity_mps)
    }),
    both("tilt", "deg", "tilt_deg", |s| Value::Number(0, s.tilt_deg)),
    // Printed in kN/m, written in N/m as every CSV stiffness is.
    Column {
        terminal: Some(("ground", "kN/m")),
        csv: None,
        value: |s| Value::Number(0, s.ground_stiffness_n_per_m / 1e3),
    },
    csv_only("ground_stiffness_n_per_m", |s| {
        Value::Number(0, s.ground_stiffness_n_per_m)
    }),
    csv_only("mr_c_max_ns_per_m", |s| {
        Value::Number(0, s.mr.c_max_ns_per_m)
    }),
    both("spring MR", "kN", "mr_peak_spring_kn", |s| {
        Value::Number(1, s.mr.peak_spring_kn)
    }),
    both("spring pas", "kN", "passive_peak_spring_kn", |s| {
        Value::Number(1, s.passive.peak_spring_kn)
    }),
    both("red", "%", "spring_reduction_pct", |s| {
        Value::Number(1, s.reductions.spring_reduction_pct)
    }),
    both("total MR", "kN", "mr_peak_total_kn", |s| {
        Value::Number(1, s.mr.peak_total_kn)
    }),
    both("total pas", "kN", "passive_peak_total_kn", |s| {
        Value::Number(1, s.passive.peak_total_kn)
    }),
    both("red", "%", "total_reduction_pct", |s| {
        Value::Number(1, s.reductions.total_reduction_pct)
    }),
    both("disp MR", "cm", "mr_max_disp_cm", |s| {
        Value::Number(1, s.mr.max_disp_cm)
    }),
    both("disp pas", "cm", "passive_max_disp_cm", |s| {
        Value::Number(1, s.passive.max_disp_cm)
    }),
    both("red", "%", "disp_reduction_pct", |s| {
        Value::Number(1, s.reductions.disp_reduction_pct)
    }),
    csv_only("mr_settle_s", |s| Value::Maybe(3, s.mr.settle_s)),
    csv_only("passive_settle_s", |s| Value::Maybe(3, s.passive.settle_s)),
    // How far the row is from the study's printed table (in JSON too).
    Column {
        terminal: Some(("vs study", "max |d|")),
        csv: None,
        value: |s| Value::Maybe(2, s.study_max_deviation),
    },
];
