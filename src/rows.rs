//! Rows read back: what `batch --rows` and `envelope --rows` wrote, for
//! the commands that merge or plot them. Input, so on the ground floor
//! with the descriptions, below the campaign and the studies that read
//! through it (the sinks only write).

/// Read back the rows `writer` (a command, as the user types it) wrote to
/// `path`, each passed through `check` (its index from 0) on the way in.
pub fn read_rows<R: serde::de::DeserializeOwned>(
    path: &std::path::Path,
    writer: &str,
    mut check: impl FnMut(usize, &R) -> Result<(), crate::error::Error>,
) -> Result<Vec<R>, crate::error::Error> {
    use crate::error::{Error, Origin};
    if path.is_dir() {
        return Err(Error::Read {
            path: path.to_path_buf(),
            source: std::io::Error::other(format!(
                "it is a folder; give the files that `{writer}` wrote"
            )),
        });
    }
    let file = std::fs::File::open(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    ::csv::Reader::from_reader(file)
        .deserialize()
        .enumerate()
        .map(|(i, row)| {
            let row: R = row.map_err(|e| Error::Parse {
                origin: Origin::File(path.display().to_string()),
                message: format!("row {}: {e} (expected the rows of `{writer}`)", i + 1),
            })?;
            check(i, &row)?;
            Ok(row)
        })
        .collect()
}
