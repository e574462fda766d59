"""The notebook-style example runs: its plot and its recording are written."""

import pathlib
import subprocess
import sys

import pytest

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python" / "campaign.py"


def test_the_campaign_example_plots_and_records(tmp_path):
    pytest.importorskip("matplotlib")
    png, rrd = tmp_path / "campaign.png", tmp_path / "landing.rrd"
    done = subprocess.run(
        [sys.executable, str(EXAMPLE), "--samples", "8", "--out", str(png), "--rrd", str(rrd)],
        capture_output=True, text=True,
    )
    assert done.returncode == 0, done.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert rrd.stat().st_size > 10_000
    # One summary line per law, the Python one among them.
    assert [line.split(":")[0].strip() for line in done.stdout.splitlines() if "peak total" in line] == [
        "mr", "passive", "custom",
    ]
