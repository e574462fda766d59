//! The house's floors: every `crate::` import of a room under `src/` goes to
//! its own floor or one below, never up, so no two rooms import each other
//! (the guide's code-layout page draws the same floors).

use std::collections::BTreeSet;
use std::path::Path;

/// The rooms of `src/`, bottom floor first: what is input or plain
/// vocabulary, the laws, the descriptions, the figures' vocabulary the
/// models fill, the models, the studies over them, the reports of
/// everything, the sinks that write reports, and the command line.
const FLOORS: &[&[&str]] = &[
    &["error", "units", "field", "rows", "trace", "memory"],
    &["damper"],
    &["description"],
    &["metrics"],
    &["model"],
    &["campaign", "study"],
    &["report"],
    &["sink"],
    &["cli"],
];

fn floor(room: &str) -> usize {
    FLOORS
        .iter()
        .position(|f| f.contains(&room))
        .unwrap_or_else(|| panic!("room {room} is on no floor: add it to FLOORS"))
}

fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn no_import_climbs_a_floor() {
    let src = Path::new("src");
    let mut files = Vec::new();
    sources(src, &mut files);
    let mut climbs = BTreeSet::new();
    for file in &files {
        let rel = file.strip_prefix(src).unwrap();
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let room = first.trim_end_matches(".rs");
        if matches!(room, "lib" | "main") {
            continue;
        }
        let text = std::fs::read_to_string(file).unwrap();
        // A room's own tests may reach anywhere.
        let code = text.split("#[cfg(test)]").next().unwrap();
        for line in code.lines() {
            let line = line.split("//").next().unwrap();
            for (at, _) in line.match_indices("crate::") {
                let rest = &line[at + "crate::".len()..];
                let to: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if to.is_empty() || to == room {
                    continue;
                }
                if floor(&to) > floor(room) {
                    climbs.insert(format!("{} -> {to}", rel.display()));
                }
            }
        }
    }
    assert!(climbs.is_empty(), "imports that climb a floor: {climbs:#?}");
    // Every room of src/ is on a floor.
    for entry in std::fs::read_dir(src).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        let room = name.trim_end_matches(".rs");
        if !matches!(room, "lib" | "main" | "bin") {
            floor(room);
        }
    }
}
