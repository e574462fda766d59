//! Campaign rows as an Arrow IPC file (`.arrow`, Feather v2): the same
//! columns as the CSV, typed, for pandas/polars/DuckDB without parsing.

use crate::campaign::LandingRow;
use crate::description::EngineKind;
use crate::error::Error;
use crate::model::three_d::{Frame, LegFrame};
use crate::trace::{LegSample, Trace};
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
    ipc_file(&campaign_batch(rows)?)
}

/// One batch in an Arrow IPC file.
fn ipc_file(batch: &RecordBatch) -> Result<Vec<u8>, Error> {
    let mut out = Vec::new();
    {
        let mut w = FileWriter::try_new(&mut out, &batch.schema()).map_err(arrow_err)?;
        w.write(batch).map_err(arrow_err)?;
        w.finish().map_err(arrow_err)?;
    }
    Ok(out)
}

/// A batch of named columns.
fn batch(columns: Vec<(&str, ArrayRef)>, nullable: fn(&str) -> bool) -> Result<RecordBatch, Error> {
    let schema = Arc::new(Schema::new(
        columns
            .iter()
            .map(|(name, a)| Field::new(*name, a.data_type().clone(), nullable(name)))
            .collect::<Vec<_>>(),
    ));
    RecordBatch::try_new(schema, columns.into_iter().map(|c| c.1).collect()).map_err(arrow_err)
}

/// The campaign's rows as one record batch: the IPC file's, and what the
/// Python package hands pyarrow.
pub fn campaign_batch(rows: &[LandingRow]) -> Result<RecordBatch, Error> {
    let text = |f: fn(&LandingRow) -> &str| -> ArrayRef {
        Arc::new(StringArray::from_iter_values(rows.iter().map(f)))
    };
    let whole = |f: fn(&LandingRow) -> u64| -> ArrayRef {
        Arc::new(UInt64Array::from_iter_values(rows.iter().map(f)))
    };
    let real = |f: fn(&LandingRow) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from_iter_values(rows.iter().map(f)))
    };
    let mut columns: Vec<(&str, ArrayRef)> = vec![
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
        ("setup", text(|r| &r.setup)),
    ];
    // The other dispersed inputs, a column each, as the CSV has them.
    for (j, &(key, _)) in rows
        .first()
        .map_or(&[][..], |r| &r.inputs)
        .iter()
        .enumerate()
    {
        columns.push((
            key,
            Arc::new(Float64Array::from_iter_values(
                rows.iter().map(|r| r.inputs[j].1),
            )),
        ));
    }
    batch(columns, nullable)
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

/// A 3D landing's samples, one row per leg per sample (sample-major), as
/// `land --csv` writes them, with the body's whole pose and velocity.
pub fn frames_batch(frames: &[Frame]) -> Result<RecordBatch, Error> {
    let legs = || {
        frames
            .iter()
            .flat_map(|f| f.legs.iter().map(move |l| (f, l)))
    };
    let leg = |g: fn(&LegFrame) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from_iter_values(legs().map(|(_, l)| g(l))))
    };
    let body = |g: fn(&Frame) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from_iter_values(legs().map(|(f, _)| g(f))))
    };
    let columns: Vec<(&str, ArrayRef)> = vec![
        ("t_s", body(|f| f.t_s)),
        (
            "leg",
            Arc::new(UInt64Array::from_iter_values(
                frames.iter().flat_map(|f| 0..f.legs.len() as u64),
            )),
        ),
        ("stroke_m", leg(|l| l.state.stroke)),
        ("stroke_rate_mps", leg(|l| l.state.stroke_rate)),
        ("body_rate_mps", leg(|l| l.state.body_rate)),
        ("c_ns_per_m", leg(|l| l.force.c_ns_per_m)),
        ("spring_n", leg(|l| l.force.spring_n)),
        ("total_n", leg(|l| l.force.total_n())),
        ("ground_normal_n", leg(|l| l.ground_normal_n)),
        ("friction_n", leg(|l| l.friction_n.length())),
        ("side_load_n", leg(|l| l.side_load_n)),
        ("foot_x_m", leg(|l| l.foot.x)),
        ("foot_y_m", leg(|l| l.foot.y)),
        ("foot_z_m", leg(|l| l.foot.z)),
        ("com_x_m", body(|f| f.com.x)),
        ("com_y_m", body(|f| f.com.y)),
        ("com_z_m", body(|f| f.com.z)),
        ("com_vx_mps", body(|f| f.com_velocity.x)),
        ("com_vy_mps", body(|f| f.com_velocity.y)),
        ("com_vz_mps", body(|f| f.com_velocity.z)),
        ("q_w", body(|f| f.pose.rotation.w)),
        ("q_x", body(|f| f.pose.rotation.x)),
        ("q_y", body(|f| f.pose.rotation.y)),
        ("q_z", body(|f| f.pose.rotation.z)),
        ("tilt_deg", body(Frame::tilt_deg)),
    ];
    batch(columns, |_| false)
}

/// A 1-DOF landing's samples, one row per sample, under the 3D batch's
/// names: the leg's force is the ground's (the leg stands on it).
pub fn trace_batch(trace: &Trace) -> Result<RecordBatch, Error> {
    let real = |g: fn(&LegSample) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from_iter_values(trace.samples.iter().map(g)))
    };
    let columns: Vec<(&str, ArrayRef)> = vec![
        ("t_s", real(|s| s.t_s)),
        (
            "leg",
            Arc::new(UInt64Array::from_iter_values(
                trace.samples.iter().map(|_| 0),
            )),
        ),
        ("stroke_m", real(|s| s.stroke_m)),
        ("stroke_rate_mps", real(|s| s.stroke_rate_mps)),
        ("c_ns_per_m", real(|s| s.c_ns_per_m)),
        ("spring_n", real(|s| s.spring_n)),
        ("total_n", real(|s| s.total_n)),
        ("ground_normal_n", real(|s| s.total_n)),
    ];
    batch(columns, |_| false)
}

/// Rows of any serialisable kind (an envelope's), typed as their JSON
/// reads: numbers as f64 or i64, text, booleans, nulls where a figure is
/// missing.
pub fn serde_batch<R: serde::Serialize>(rows: &[R]) -> Result<RecordBatch, Error> {
    let values = rows
        .iter()
        .map(serde_json::to_value)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Error::Usage(format!("could not encode the rows: {e}")))?;
    let schema = arrow::json::reader::infer_json_schema_from_iterator(values.iter().map(Ok))
        .map_err(arrow_err)?;
    let mut decoder = arrow::json::ReaderBuilder::new(Arc::new(schema.clone()))
        .build_decoder()
        .map_err(arrow_err)?;
    decoder.serialize(&values).map_err(arrow_err)?;
    let batch = decoder
        .flush()
        .map_err(arrow_err)?
        .unwrap_or_else(|| RecordBatch::new_empty(Arc::new(schema)));
    // JSON's objects come back in key order: put the columns in the
    // struct's, as the CSV's header has them.
    let mut header = ::csv::Writer::from_writer(Vec::new());
    if let Some(first) = rows.first() {
        header
            .serialize(first)
            .expect("a row serialises, as it did to JSON");
    }
    let header =
        String::from_utf8(header.into_inner().expect("in-memory writer")).expect("csv is UTF-8");
    let order = header
        .lines()
        .next()
        .unwrap_or_default()
        .split(',')
        .filter_map(|name| batch.schema().index_of(name).ok())
        .collect::<Vec<_>>();
    if order.len() == batch.num_columns() {
        batch.project(&order).map_err(arrow_err)
    } else {
        Ok(batch)
    }
}

/// The rows of a report's column list (Table 2's), as its CSV has them:
/// each column under its CSV key, text as text, every figure as f64 (null
/// where the CSV field is empty).
pub fn columns_batch<R>(
    columns: &[super::columns::Column<R>],
    rows: &[R],
) -> Result<RecordBatch, Error> {
    use super::columns::Value;
    let columns: Vec<(&str, ArrayRef)> = columns
        .iter()
        .filter_map(|c| c.csv.map(|key| (key, c)))
        .map(|(key, c)| {
            let values: Vec<Value> = rows.iter().map(|r| (c.value)(r)).collect();
            let array: ArrayRef = if matches!(values.first(), Some(Value::Text(_))) {
                Arc::new(StringArray::from_iter_values(values.iter().map(
                    |v| match v {
                        Value::Text(t) => t.clone(),
                        _ => String::new(),
                    },
                )))
            } else {
                Arc::new(
                    values
                        .iter()
                        .map(|v| match v {
                            Value::Number(_, x) => Some(*x),
                            Value::Maybe(_, x) => *x,
                            Value::Text(_) => None,
                        })
                        .collect::<Float64Array>(),
                )
            };
            (key, array)
        })
        .collect();
    batch(columns, |_| true)
}
