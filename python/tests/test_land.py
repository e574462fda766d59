"""A landing through Python: its report is land --json's, its trace the
samples behind that report."""

import json

import numpy as np
import pytest
import touchdown


def test_the_report_is_land_json(cli):
    landing = touchdown.land(vehicle="booster", legs=4, tilt=10, engine="reduced", damper="mr")
    code, out, _ = cli(
        "land", "--vehicle", "booster", "--legs", "4", "--tilt", "10",
        "--engine", "reduced", "--damper", "mr", "--json", "--no-rrd",
    )
    assert code == 0
    assert landing.report == json.loads(out)
    assert landing.report["runs"][0]["damper"] == "mr"


@pytest.mark.parametrize("engine", ["rapier", "reduced"])
def test_the_trace_holds_the_reports_figures(engine):
    landing = touchdown.land(vehicle="booster", legs=4, tilt=10, engine=engine, damper="both")
    assert list(landing.traces) == ["mr", "passive"]
    for run in landing.report["runs"]:
        trace = landing.traces[run["damper"]]
        samples = len(trace.time)
        assert trace.legs == 4
        for name in ("stroke", "stroke_rate", "c", "spring", "total", "ground_normal", "friction"):
            assert getattr(trace, name).shape == (samples, 4), name
        assert trace.position.shape == (samples, 3)
        assert trace.orientation.shape == (samples, 4)
        # A unit quaternion every sample; time in dt steps from 0.
        assert np.allclose(np.linalg.norm(trace.orientation, axis=1), 1.0, atol=1e-12)
        assert trace.time[0] == 0.0
        assert np.allclose(np.diff(trace.time), 1e-3)
        # Each leg's peaks and stroke are the report's, from the samples
        # (the report prints kN and cm).
        for leg, figures in enumerate(run["legs"]):
            assert trace.total[:, leg].max() / 1e3 == pytest.approx(figures["peak_total_kn"], abs=1e-9)
            assert trace.spring[:, leg].max() / 1e3 == pytest.approx(figures["peak_spring_kn"], abs=1e-9)
            assert trace.stroke[:, leg].max() * 100 == pytest.approx(figures["max_stroke_cm"], abs=1e-9)
        # The body's tilt is the orientation's: the angle of its axis from up.
        w, x, y, z = trace.orientation.T
        axis_z = 1.0 - 2.0 * (x * x + y * y)
        tilt = np.degrees(np.arccos(np.clip(axis_z, -1, 1)))
        assert np.allclose(tilt, trace.tilt_deg, atol=1e-9)
        assert trace.tilt_deg[0] == pytest.approx(10.0, abs=1e-9)


def test_a_one_dof_trace_is_the_leg():
    landing = touchdown.land(model="1dof", scenario="S2", damper="passive")
    trace = landing.trace
    assert trace.legs == 1 and trace.position is None
    run = landing.report["runs"][0]
    assert trace.spring.max() / 1e3 == pytest.approx(run["peak_spring_kn"], abs=1e-9)
    assert trace.total.max() / 1e3 == pytest.approx(run["peak_total_kn"], abs=1e-9)
    # The spring is k_eff x, every sample: 150 kN/m and 800 kN/m in series.
    k_eff = 150e3 * 800e3 / (150e3 + 800e3)
    assert np.allclose(trace.spring[:, 0], k_eff * np.maximum(trace.stroke[:, 0], 0.0), rtol=1e-12)


def test_a_recording_is_written_only_when_asked(tmp_path):
    path = tmp_path / "landing.rrd"
    landing = touchdown.land(model="1dof", scenario="S2", rrd=path)
    assert landing.recording == str(path)
    assert path.stat().st_size > 1000
    assert touchdown.land(model="1dof", scenario="S2").recording is None


def test_bad_inputs_raise_the_command_lines_message(cli):
    for kwargs, argv in [
        (dict(tilt=95), ["--tilt=95"]),
        (dict(vehicle="nonesuch"), ["--vehicle", "nonesuch"]),
        (dict(damper="nonesuch"), ["--damper", "nonesuch"]),
        (dict(slope=-1), ["--slope=-1"]),
    ]:
        with pytest.raises(ValueError) as raised:
            touchdown.land(**kwargs)
        code, _, err = cli("land", "--no-rrd", *argv)
        assert code == 2, argv
        message = str(raised.value)
        assert message and message in err, (message, err)
    with pytest.raises(ValueError, match="returned"):
        touchdown.land(json=True)
