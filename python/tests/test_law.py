"""A damper law written in Python: the built-in skyhook, rewritten, lands
the same landings; its exceptions stop the landing as themselves."""

import numpy as np
import pyarrow.compute as pc
import pytest
import touchdown


def skyhook(state):
    """The study's two-state skyhook: field on while the strut compresses."""
    return state.c_max if state.stroke_rate > 0.0 else state.c_min


SKYHOOK = touchdown.Law(skyhook)
SCENARIOS = [f"S{i}" for i in range(1, 10)]


def _figures(run):
    return {k: v for k, v in run.items() if k != "damper"}


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_the_python_skyhook_is_table_2s_mr_to_the_bit(scenario):
    landing = touchdown.land(model="1dof", scenario=scenario, damper=["mr", SKYHOOK])
    mr, custom = landing.report["runs"]
    assert (mr["damper"], custom["damper"]) == ("mr", "custom")
    assert _figures(custom) == _figures(mr)
    for name in ("stroke", "stroke_rate", "c", "spring", "total"):
        assert np.array_equal(getattr(landing.traces["custom"], name), getattr(landing.traces["mr"], name))


@pytest.mark.parametrize("engine", ["rapier", "reduced"])
def test_the_python_skyhook_lands_the_3d_booster_as_mr(engine):
    landing = touchdown.land(vehicle="booster", legs=4, tilt=10, engine=engine, damper=["mr", SKYHOOK])
    mr, custom = (landing.traces[k] for k in ("mr", "custom"))
    for name in ("stroke", "c", "spring", "total", "ground_normal", "friction", "position"):
        a, b = getattr(mr, name), getattr(custom, name)
        scale = max(np.abs(a).max(), 1.0)
        assert np.abs(a - b).max() <= 1e-9 * scale, name


def test_a_force_law_is_turned_into_the_coefficient_that_delivers_it():
    # A constant 20 kN while compressing: c = F / stroke rate, clamped to
    # the device; the delivered force is 20 kN wherever c was not clamped.
    law = touchdown.Law(lambda s: 20e3, returns="force")
    trace = touchdown.land(model="1dof", scenario="S2", damper=law).trace
    c_max = touchdown.land(model="1dof", scenario="S2", damper="mr").trace.c.max()
    rate = trace.stroke_rate[:-1, 0]
    c = trace.c[1:, 0]  # sample i+1 carries the coefficient chosen at sample i
    free = (rate > 0) & (c > 500.0) & (c < c_max)
    assert free.sum() > 100
    assert np.allclose(c[free] * rate[free], 20e3, rtol=1e-12)
    assert c.min() == 500.0 and c.max() == c_max


def test_the_state_is_what_the_law_sees():
    seen = []

    def law(state):
        seen.append((state.time, state.stroke, state.stroke_rate, state.body_rate, state.c_min, state.c_max))
        return state.c_min

    landing = touchdown.land(model="1dof", scenario="S2", damper=touchdown.Law(law))
    trace = landing.trace
    seen = np.array(seen)
    # Asked once for the first sample's coefficient, then once a step.
    assert len(seen) == len(trace.time)
    assert np.array_equal(seen[:, 0], trace.time)
    assert np.array_equal(seen[:, 1], trace.stroke[:, 0])
    assert np.array_equal(seen[:, 2], trace.stroke_rate[:, 0])
    assert np.array_equal(seen[:, 3], seen[:, 2])  # the 1-DOF ground is inertial
    assert (seen[:, 4] == 500.0).all() and (seen[:, 5] > 500.0).all()


class Boom(RuntimeError):
    pass


def test_an_exception_in_the_law_stops_the_landing_with_its_traceback():
    calls = []

    def law(state):
        calls.append(state.time)
        if state.time >= 0.1:
            raise Boom(f"failed at t = {state.time}")
        return state.c_max

    for kwargs in (dict(model="1dof", scenario="S2"), dict(engine="rapier"), dict(engine="reduced")):
        calls.clear()
        with pytest.raises(Boom, match="failed at t = 0.1") as raised:
            touchdown.land(damper=touchdown.Law(law), **kwargs)
        # Stopped where it raised, not at the landing's end (3 s).
        assert max(calls) < 0.11
        frames = [t.name for t in raised.traceback]
        assert "law" in frames


def test_an_exception_in_a_campaigns_law_stops_the_campaign():
    def law(state):
        raise Boom("no")

    with pytest.raises(Boom):
        touchdown.batch(campaign="dispersed-s2", samples=16, model="3d", engine="reduced",
                        damper=touchdown.Law(law))


def test_a_law_that_returns_nonsense_says_so():
    with pytest.raises(TypeError):
        touchdown.land(model="1dof", scenario="S2", damper=touchdown.Law(lambda s: "fast"))
    with pytest.raises(ValueError, match="returns"):
        touchdown.Law(skyhook, returns="velocity")
    with pytest.raises(TypeError):
        touchdown.Law(3.0)


def test_the_python_law_in_a_campaign_and_an_envelope():
    rows = touchdown.batch(campaign="dispersed-s2", samples=12, model="1dof", damper=["mr", SKYHOOK])
    by_law = {law: rows.filter(pc.equal(rows.column("damper"), law)) for law in ("mr", "custom")}
    for column in ("peak_total_n", "peak_spring_n", "max_stroke_m"):
        assert by_law["mr"].column(column).equals(by_law["custom"].column(column))
    cells = touchdown.envelope(envelope="slope-drift", shard="0/5", engine="reduced", damper=SKYHOOK)
    assert set(cells.column("damper").to_pylist()) == {"custom"}


def test_a_campaign_with_a_python_law_is_the_same_on_one_thread_or_two():
    # On two worker threads the calls interleave under the GIL; each
    # landing's law must still see only its own struts.
    one, two = (
        touchdown.batch(campaign="dispersed-s2", samples=24, model="3d", engine="reduced",
                        damper=["mr", SKYHOOK], threads=threads)
        for threads in (1, 2)
    )
    assert one.equals(two)
    mr = one.filter(pc.equal(one.column("damper"), "mr"))
    custom = one.filter(pc.equal(one.column("damper"), "custom"))
    assert mr.column("peak_total_n").equals(custom.column("peak_total_n"))
