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
    /// The blueprint store: per entity, each string-valued component's
    /// values (a view's name, class and origin, its contents' queries).
    pub blueprint: BTreeMap<String, BTreeMap<String, Vec<String>>>,
    /// Static data: per entity, each component's number of values (a
    /// mesh's vertices, a set of ellipsoids' centres).
    pub statics: BTreeMap<String, BTreeMap<String, usize>>,
    /// Static colours (RGBA as Rerun packs them) and labels, per entity.
    pub colors: BTreeMap<String, Vec<u32>>,
    pub labels: BTreeMap<String, Vec<String>>,
    /// Every store the file's chunks belong to (the recording's and the
    /// blueprint's ids), and every timeline of every chunk.
    pub stores: BTreeSet<String>,
    pub timelines: BTreeSet<String>,
}

/// A view of the recording's blueprint.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    pub name: String,
    pub class: String,
    pub origin: String,
    pub contents: Vec<String>,
    /// Its `PlotLegend` corner, as Rerun's `Corner2D` number (2: right
    /// top), if the blueprint sets one.
    pub legend_corner: Option<String>,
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

    /// The blueprint's views, by name.
    pub fn views(&self) -> BTreeMap<String, View> {
        let one = |values: Option<&Vec<String>>| values.and_then(|v| v.last().cloned());
        self.blueprint
            .iter()
            .filter_map(|(entity, parts)| {
                let name = one(parts.get("ViewBlueprint:display_name"))?;
                let contents = self
                    .blueprint
                    .get(&format!("{entity}/ViewContents"))
                    .and_then(|c| c.get("ViewContents:query"))
                    .cloned()
                    .unwrap_or_default();
                let view = View {
                    name: name.clone(),
                    class: one(parts.get("ViewBlueprint:class_identifier")).unwrap_or_default(),
                    origin: one(parts.get("ViewBlueprint:space_origin")).unwrap_or_default(),
                    contents,
                    legend_corner: self
                        .blueprint
                        .get(&format!("{entity}/PlotLegend"))
                        .and_then(|l| one(l.get("PlotLegend:corner"))),
                };
                Some((name, view))
            })
            .collect()
    }
}

/// The strings a column holds: a list of strings per row, or one per row.
fn strings(column: &dyn Array) -> Vec<String> {
    use rerun::external::arrow::datatypes::DataType;
    match column.data_type() {
        DataType::Utf8 => {
            let c = column.as_string::<i32>();
            (0..c.len())
                .filter(|&i| c.is_valid(i))
                .map(|i| c.value(i).to_string())
                .collect()
        }
        DataType::List(_) => {
            let lists = column.as_list::<i32>();
            (0..lists.len())
                .filter(|&i| lists.is_valid(i))
                .flat_map(|i| strings(lists.value(i).as_ref()))
                .collect()
        }
        // Enums (a legend's corner) are small integers.
        DataType::UInt8 => {
            let c = column.as_primitive::<rerun::external::arrow::datatypes::UInt8Type>();
            (0..c.len())
                .filter(|&i| c.is_valid(i))
                .map(|i| c.value(i).to_string())
                .collect()
        }
        _ => vec![],
    }
}

/// Decode `path` (an .rrd): the recording store's series and the
/// blueprint's views.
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
        let chunk = Chunk::from_arrow_msg(&arrow).expect("a chunk decodes");
        back.stores.insert(store.to_string());
        back.timelines
            .extend(chunk.timelines().keys().map(|t| t.as_str().to_string()));
        if store.kind() == rerun::StoreKind::Blueprint {
            let batch = chunk.to_record_batch().expect("a chunk is a record batch");
            let parts = back
                .blueprint
                .entry(chunk.entity_path().to_string())
                .or_default();
            for (field, column) in batch.schema().fields().iter().zip(batch.columns()) {
                let values = strings(column.as_ref());
                if !values.is_empty() {
                    parts
                        .entry(field.name().clone())
                        .or_default()
                        .extend(values);
                }
            }
            continue;
        }
        let entity = chunk.entity_path().to_string();
        // Rerun's own recording properties (/__properties), not touchdown's.
        if entity.starts_with("/__") {
            continue;
        }
        back.entities.insert(entity.clone());
        if chunk.is_static() {
            let batch = chunk.to_record_batch().expect("a chunk is a record batch");
            let parts = back.statics.entry(entity.clone()).or_default();
            for (field, column) in batch.schema().fields().iter().zip(batch.columns()) {
                if let Some(lists) = column.as_list_opt::<i32>()
                    && !lists.is_empty()
                    && lists.is_valid(0)
                {
                    parts.insert(field.name().clone(), lists.value(0).len());
                    let values = lists.value(0);
                    if field.name().ends_with(":colors") {
                        let c =
                            values.as_primitive::<rerun::external::arrow::datatypes::UInt32Type>();
                        back.colors
                            .entry(entity.clone())
                            .or_default()
                            .extend(c.values().iter().copied());
                    } else if field.name().ends_with(":labels") {
                        back.labels
                            .entry(entity.clone())
                            .or_default()
                            .extend(strings(values.as_ref()));
                    }
                }
            }
            continue;
        }
        if !chunk.timelines().keys().any(|t| t.as_str() == "sim_time") {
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
