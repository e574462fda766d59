//! An Arrow IPC file read back with the arrow crate's own reader, as the
//! same JSON shape the Python cross-check prints (`tests/arrow_read.py`):
//! {"rows": n, "types": {name: pyarrow's type name}, "columns": {name:
//! [values, null as null]}}.

use arrow::array::{Array, AsArray};
use arrow::datatypes::{DataType, Float64Type, UInt64Type};
use arrow::ipc::reader::FileReader;
use serde_json::{Map, Value, json};
use std::path::Path;

pub fn read_arrow(path: &Path) -> Value {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let reader = FileReader::try_new(file, None).expect("an Arrow IPC file");
    let schema = reader.schema();
    let mut columns: Vec<Vec<Value>> = vec![vec![]; schema.fields().len()];
    for batch in reader {
        let batch = batch.expect("a record batch");
        for (values, column) in columns.iter_mut().zip(batch.columns()) {
            for row in 0..column.len() {
                values.push(if column.is_null(row) {
                    Value::Null
                } else {
                    match column.data_type() {
                        DataType::UInt64 => json!(column.as_primitive::<UInt64Type>().value(row)),
                        DataType::Float64 => json!(column.as_primitive::<Float64Type>().value(row)),
                        DataType::Boolean => json!(column.as_boolean().value(row)),
                        DataType::Utf8 => json!(column.as_string::<i32>().value(row)),
                        other => panic!("no reader for {other}"),
                    }
                });
            }
        }
    }
    let name = |t: &DataType| match t {
        DataType::UInt64 => "uint64",
        DataType::Float64 => "double",
        DataType::Boolean => "bool",
        DataType::Utf8 => "string",
        other => panic!("no name for {other}"),
    };
    let mut types = Map::new();
    let mut by_name = Map::new();
    for (field, values) in schema.fields().iter().zip(columns) {
        types.insert(field.name().clone(), json!(name(field.data_type())));
        by_name.insert(field.name().clone(), Value::Array(values));
    }
    let rows = by_name
        .values()
        .next()
        .and_then(Value::as_array)
        .map_or(0, Vec::len);
    json!({"rows": rows, "types": types, "columns": by_name})
}
