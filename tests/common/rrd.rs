//! A recording read back in Rust with the rerun crate's own decoder (the
//! one its viewer uses), not with the writer that wrote it.

use rerun::external::arrow::array::{Array, AsArray};
use rerun::external::arrow::datatypes::Float64Type;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// What a recording holds: every entity path touchdown logged to its
/// recording store, the rows each has on the `sim_time` timeline, and every
/// scalar series.
#[derive(Debug, Default)]
pub struct Recorded {
    pub entities: BTreeSet<String>,
    pub rows: BTreeMap<String, usize>,
    pub series: BTreeMap<String, Vec<f64>>,
}

impl Recorded {
    /// The largest value a recorded series reached.
    pub fn series_max(&self, path: &str) -> f64 {
        self.series
            .get(path)
            .unwrap_or_else(|| panic!("{path} missing"))
            .iter()
            .copied()
            .fold(f64::MIN, f64::max)
    }

    pub fn rows(&self, path: &str) -> usize {
        self.rows.get(path).copied().unwrap_or(0)
    }
}

/// Decode `path` (an .rrd): the recording store's chunks; the blueprint's
/// are left out.
pub fn read_rrd(path: &Path) -> Recorded {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let messages = DecoderApp::decode_eager(std::io::BufReader::new(file))
        .unwrap_or_else(|e| panic!("{} is not an .rrd: {e}", path.display()));
    let mut back = Recorded::default();
    for msg in messages {
        let msg = msg.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let LogMsg::ArrowMsg(store, arrow) = msg else {
            continue;
        };
        if store.kind() != rerun::StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).expect("a chunk decodes");
        let entity = chunk.entity_path().to_string();
        // Rerun's own recording properties (/__properties), not touchdown's.
        if entity.starts_with("/__") {
            continue;
        }
        back.entities.insert(entity.clone());
        if chunk.is_static() || !chunk.timelines().keys().any(|t| t.as_str() == "sim_time") {
            continue;
        }
        *back.rows.entry(entity.clone()).or_default() += chunk.num_rows();
        let batch = chunk.to_record_batch().expect("a chunk is a record batch");
        if let Some(column) = batch.column_by_name("Scalars:scalars") {
            let lists = column.as_list::<i32>();
            let values = back.series.entry(entity).or_default();
            for row in 0..lists.len() {
                if lists.is_valid(row) {
                    let v = lists.value(row);
                    let v = v.as_primitive::<Float64Type>();
                    if !v.is_empty() {
                        values.push(v.value(0));
                    }
                }
            }
        }
    }
    back
}
