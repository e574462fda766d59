"""Campaign and envelope rows as Arrow: the command line's rows, typed."""

import csv
import io
import json

import pyarrow as pa
import pyarrow.feather as feather
import pytest
import touchdown


def _same_as_csv(table: pa.Table, text: str):
    printed = list(csv.DictReader(io.StringIO(text)))
    assert table.num_rows == len(printed)
    assert table.column_names == list(printed[0].keys())
    for ours, theirs in zip(table.to_pylist(), printed):
        for key, value in theirs.items():
            got = ours[key]
            if value == "":
                assert got in (None, ""), key
            elif isinstance(got, bool):
                assert str(got).lower() == value, key
            elif isinstance(got, (int, float)):
                assert got == float(value), key
            else:
                assert got == value, key


def test_campaign_rows_are_the_command_lines(cli, tmp_path):
    rows = touchdown.batch(campaign="dispersed-s2", samples=24, model="3d", engine="reduced")
    assert rows.num_rows == 48  # 24 samples x mr and passive
    code, out, _ = cli(
        "batch", "--campaign", "dispersed-s2", "--samples", "24", "--model", "3d",
        "--engine", "reduced", "--rows", str(tmp_path / "rows.csv"),
        "--arrow", str(tmp_path / "rows.arrow"), "--json", "-q",
    )
    assert code == 0
    _same_as_csv(rows, (tmp_path / "rows.csv").read_text())
    # The same typed columns as batch --arrow, value for value.
    written = feather.read_table(tmp_path / "rows.arrow")
    assert rows.schema.remove_metadata() == written.schema.remove_metadata()
    assert rows.to_pylist() == written.to_pylist()
    assert touchdown.report(rows) == json.loads(out)


def test_campaign_rows_go_to_pandas_and_a_seed_repeats_them():
    rows = touchdown.batch(campaign="dispersed-s2", samples=8, model="1dof", seed=7)
    frame = rows.to_pandas()
    assert set(frame["damper"]) == {"mr", "passive"}
    assert (frame["peak_total_n"] > 0).all()
    again = touchdown.batch(campaign="dispersed-s2", samples=8, model="1dof", seed=7)
    assert rows.equals(again)
    other = touchdown.batch(campaign="dispersed-s2", samples=8, model="1dof", seed=8)
    assert not rows.equals(other)


def test_envelope_rows_are_the_command_lines(cli, tmp_path):
    # A small shard of the shipped envelope: its first line of cells.
    rows = touchdown.envelope(envelope="slope-drift", shard="0/5", engine="reduced")
    code, out, _ = cli(
        "envelope", "--envelope", "slope-drift", "--shard", "0/5", "--engine", "reduced",
        "--rows", str(tmp_path / "rows.csv"), "--json", "-q",
    )
    assert code == 0
    _same_as_csv(rows, (tmp_path / "rows.csv").read_text())
    assert touchdown.report(rows) == json.loads(out)


def test_a_bad_campaign_raises_the_command_lines_message(cli):
    with pytest.raises(ValueError) as raised:
        touchdown.batch(campaign="dispersed-s2", samples=0)
    code, _, err = cli("batch", "--campaign", "dispersed-s2", "--samples", "0", "-q")
    assert code == 2
    assert str(raised.value) in err


def test_a_long_call_lets_other_python_threads_run():
    # While a campaign lands on a worker thread, this thread keeps
    # running: the call released the GIL (held, it would stall here for
    # the whole campaign).
    import threading
    import time

    done = threading.Event()

    def campaign():
        touchdown.batch(campaign="dispersed-s2", samples=48, model="3d", engine="reduced",
                        damper="mr", threads=1)
        done.set()

    worker = threading.Thread(target=campaign)
    start = time.perf_counter()
    worker.start()
    beats = [start]
    while not done.is_set():
        time.sleep(0.005)
        beats.append(time.perf_counter())
    worker.join()
    took = beats[-1] - start
    longest = max(b - a for a, b in zip(beats, beats[1:]))
    assert took > 0.2, took  # long enough to tell
    assert longest < took / 4, (longest, took)
