"""Table 2 through Python: the study's printed table, and the CLI's."""

import csv
import io
import json

import pytest
import touchdown

# The study's Table 2 (../shared/MODEL.md): MR and passive peak spring,
# peak total (kN) and maximum displacement (cm), S1..S9.
PRINTED = {
    "S1": (49.7, 73.8, 66.6, 79.0, 39.4, 58.5),
    "S2": (55.1, 91.1, 128.2, 99.8, 43.6, 72.1),
    "S3": (80.5, 136.4, 256.3, 154.6, 63.7, 108.0),
    "S4": (56.1, 94.8, 134.7, 103.3, 40.2, 67.9),
    "S5": (52.2, 78.3, 105.6, 88.1, 60.9, 91.4),
    "S6": (55.0, 90.9, 127.7, 99.7, 43.6, 72.0),
    "S7": (54.8, 90.5, 126.2, 99.1, 43.4, 71.6),
    "S8": (82.5, 142.2, 265.3, 159.5, 59.1, 101.9),
    "S9": (101.1, 173.8, 347.0, 196.9, 72.5, 124.5),
}
COLUMNS = (
    "mr_peak_spring_kn",
    "passive_peak_spring_kn",
    "mr_peak_total_kn",
    "passive_peak_total_kn",
    "mr_max_disp_cm",
    "passive_max_disp_cm",
)


def test_table_2_is_the_studys_to_its_printed_digit():
    rows = touchdown.table().to_pylist()
    assert [r["id"] for r in rows] == list(PRINTED)
    for row in rows:
        for column, printed in zip(COLUMNS, PRINTED[row["id"]]):
            # Printed to 0.1: an exact model is within 0.05 (S1's MR
            # displacement, 39.35 cm, within 0.06).
            assert abs(row[column] - printed) <= 0.06, (row["id"], column, row[column])


def test_table_2_is_the_command_lines_to_the_bit(cli):
    table = touchdown.table()
    code, out, _ = cli("table", "--csv")
    assert code == 0
    printed = list(csv.DictReader(io.StringIO(out)))
    assert table.column_names == list(printed[0].keys())
    for ours, theirs in zip(table.to_pylist(), printed):
        for key, value in theirs.items():
            if key == "id":
                assert ours[key] == value
            elif value == "":
                assert ours[key] is None
            else:
                assert ours[key] == float(value), key
    code, out, _ = cli("table", "--json")
    assert touchdown.report(table) == json.loads(out)


def test_a_flag_changes_the_table_as_on_the_command_line(cli):
    table = touchdown.table(c_passive=20000.0, dt=5e-4)
    _, out, _ = cli("table", "--json", "--c-passive", "20000", "--dt", "0.0005")
    assert touchdown.report(table) == json.loads(out)
    assert table.column("passive_peak_total_kn")[1].as_py() != 99.8


def test_a_bad_input_raises_the_command_lines_message(cli):
    with pytest.raises(ValueError) as raised:
        touchdown.table(dt=-1.0)
    code, _, err = cli("table", "--dt=-1")
    assert code == 2
    assert str(raised.value) in err
    assert "dt" in str(raised.value)
