"""Read a touchdown .rrd with the official Rerun reader and print what the
Rust test checks, as JSON: every entity path, the number of rows each one
has on the sim_time timeline, and every scalar series' values.

    python tests/rrd_read.py RECORDING.rrd
"""

import json
import sys

from rerun.experimental import RrdReader


def main(path: str) -> None:
    store = RrdReader(path).store()
    entities = sorted(store.schema().entity_paths())
    rows: dict[str, int] = {}
    series: dict[str, list[float]] = {}
    for chunk in store.stream().to_chunks():
        if chunk.is_static or "sim_time" not in chunk.timeline_names:
            continue
        entity = chunk.entity_path
        rows[entity] = rows.get(entity, 0) + chunk.num_rows
        batch = chunk.to_record_batch()
        if "Scalars:scalars" in batch.schema.names:
            values = [v[0] for v in batch.column("Scalars:scalars").to_pylist() if v]
            series.setdefault(entity, []).extend(values)
    json.dump({"entities": entities, "rows": rows, "series": series}, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
