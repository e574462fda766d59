//! Campaign rows as an Arrow IPC file (`.arrow`, Feather v2): the same
//! columns as the CSV, typed, for pandas/polars/DuckDB without parsing.

use crate::campaign::LandingRow;
use crate::description::EngineKind;
use crate::error::Error;
use arrow::array::{ArrayRef, BooleanArray, Float64Array, StringArray, UInt64Array};
use arrow::datatypes::{Field, Schema};
use arrow::ipc::writer::FileWriter;
use arrow::record_batch::RecordBatch;
use std::sync::Arc;

fn arrow_err(e: arrow::error::ArrowError) -> Error {
    Error::Usage(format!("could not encode the rows as Arrow: {e}"))
}

/// The rows as one record batch in an Arrow IPC file.
pub fn campaign_rows(rows: &[LandingRow]) -> Result<Vec<u8>, Error> {
    let text = |f: fn(&LandingRow) -> &str| -> ArrayRef {
        Arc::new(StringArray::from_iter_values(rows.iter().map(f)))
    };
    let whole = |f: fn(&LandingRow) -> u64| -> ArrayRef {
        Arc::new(UInt64Array::from_iter_values(rows.iter().map(f)))
    };
    let real = |f: fn(&LandingRow) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from_iter_values(rows.iter().map(f)))
    };
    let columns: Vec<(&str, ArrayRef)> = vec![
        ("campaign", text(|r| &r.campaign)),
        ("seed", whole(|r| r.seed)),
        ("samples", whole(|r| r.samples as u64)),
        ("model", text(|r| r.model.name())),
        ("engine", text(|r| r.engine.map_or("", EngineKind::name))),
        ("sample", whole(|r| r.sample as u64)),
        ("damper", text(|r| r.damper.name())),
        ("velocity_mps", real(|r| r.velocity_mps)),
        ("tilt_deg", real(|r| r.tilt_deg)),
        ("tilt_azimuth_deg", real(|r| r.tilt_azimuth_deg)),
        ("drift_mps", real(|r| r.drift_mps)),
        ("drift_azimuth_deg", real(|r| r.drift_azimuth_deg)),
        (
            "ground_stiffness_n_per_m",
            real(|r| r.ground_stiffness_n_per_m),
        ),
        ("mu", real(|r| r.mu)),
        ("mass_kg", real(|r| r.mass_kg)),
        ("slope_deg", real(|r| r.slope_deg)),
        ("slope_azimuth_deg", real(|r| r.slope_azimuth_deg)),
        ("peak_spring_n", real(|r| r.peak_spring_n)),
        ("peak_total_n", real(|r| r.peak_total_n)),
        ("max_stroke_m", real(|r| r.max_stroke_m)),
        ("peak_decel_g", real(|r| r.peak_decel_g)),
        (
            "bottomed_out",
            Arc::new(
                rows.iter()
                    .map(|r| r.bottomed_out)
                    .collect::<BooleanArray>(),
            ),
        ),
        (
            "tipped_over",
            Arc::new(rows.iter().map(|r| r.tipped_over).collect::<BooleanArray>()),
        ),
        ("outcome", text(|r| r.outcome.map_or("", |o| o.name()))),
        (
            "settle_s",
            Arc::new(rows.iter().map(|r| r.settle_s).collect::<Float64Array>()),
        ),
        (
            "problems",
            Arc::new(
                rows.iter()
                    .map(|r| r.problems.as_deref())
                    .collect::<StringArray>(),
            ),
        ),
        (
            "max_crushed_m",
            Arc::new(
                rows.iter()
                    .map(|r| r.max_crushed_m)
                    .collect::<Float64Array>(),
            ),
        ),
        (
            "min_nozzle_clearance_m",
            Arc::new(
                rows.iter()
                    .map(|r| r.min_nozzle_clearance_m)
                    .collect::<Float64Array>(),
            ),
        ),
        (
            "peak_secondary_n",
            Arc::new(
                rows.iter()
                    .map(|r| r.peak_secondary_n)
                    .collect::<Float64Array>(),
            ),
        ),
    ];
    let schema = Arc::new(Schema::new(
        columns
            .iter()
            .map(|(name, a)| Field::new(*name, a.data_type().clone(), nullable(name)))
            .collect::<Vec<_>>(),
    ));
    let batch = RecordBatch::try_new(schema.clone(), columns.into_iter().map(|c| c.1).collect())
        .map_err(arrow_err)?;
    let mut out = Vec::new();
    {
        let mut w = FileWriter::try_new(&mut out, &schema).map_err(arrow_err)?;
        w.write(&batch).map_err(arrow_err)?;
        w.finish().map_err(arrow_err)?;
    }
    Ok(out)
}

/// The optional figures are nullable whether or not this batch has nulls,
/// so every shard's file has the same schema.
fn nullable(name: &str) -> bool {
    matches!(
        name,
        "bottomed_out"
            | "tipped_over"
            | "settle_s"
            | "problems"
            | "max_crushed_m"
            | "min_nozzle_clearance_m"
            | "peak_secondary_n"
    )
}
