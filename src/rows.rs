//! Rows read back: what `batch --rows` and `envelope --rows` wrote, for
//! the commands that merge or plot them. Input, so on the ground floor
//! with the descriptions, below the campaign and the studies that read
//! through it (the sinks only write).

/// Read back the rows `writer` (a command, as the user types it) wrote to
/// `path`, each passed through `check` (its index from 0) on the way in.
pub fn read_rows<R: serde::de::DeserializeOwned>(
    path: &std::path::Path,
    writer: &str,
    check: impl FnMut(usize, &R) -> Result<(), crate::error::Error>,
) -> Result<Vec<R>, crate::error::Error> {
    read_records(
        path,
        writer,
        |headers, record| record.deserialize(Some(headers)).map_err(|e| e.to_string()),
        check,
    )
}

/// The same, each record made into a row by `parse` (with the file's
/// header), for rows with columns of their own beyond their struct's.
pub fn read_records<R>(
    path: &std::path::Path,
    writer: &str,
    mut parse: impl FnMut(&::csv::StringRecord, &::csv::StringRecord) -> Result<R, String>,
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
    let mut reader = ::csv::Reader::from_reader(file);
    let origin = || Origin::File(path.display().to_string());
    let headers = reader.headers().cloned().map_err(|e| Error::Parse {
        origin: origin(),
        message: format!("its header: {e} (expected the rows of `{writer}`)"),
    })?;
    reader
        .records()
        .enumerate()
        .map(|(i, record)| {
            let row = record
                .map_err(|e| e.to_string())
                .and_then(|r| parse(&headers, &r))
                .map_err(|e| Error::Parse {
                    origin: origin(),
                    message: format!("row {}: {e} (expected the rows of `{writer}`)", i + 1),
                })?;
            check(i, &row)?;
            Ok(row)
        })
        .collect()
}
