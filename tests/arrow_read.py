"""Read an Arrow IPC file with pyarrow (installed with rerun-sdk) and print
its columns as JSON: {"rows": n, "columns": {name: [values, null as None]}}."""
import json
import sys

import pyarrow as pa

table = pa.ipc.open_file(sys.argv[1]).read_all()
print(json.dumps({
    "rows": table.num_rows,
    "types": {f.name: str(f.type) for f in table.schema},
    "columns": {name: table.column(name).to_pylist() for name in table.column_names},
}))
