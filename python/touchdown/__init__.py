"""touchdown: rocket boosters and landers touching down on legs.

The command line's commands as functions, built from the same crate:
keyword arguments are named as the flags are (``tilt=10`` is ``--tilt 10``,
``c_passive=8000`` is ``--c-passive 8000``), results come back as the
documents ``--json`` prints and as pyarrow tables, and a damper law can be
written in Python::

    import touchdown
    landing = touchdown.land(vehicle="booster", legs=4, tilt=10, damper="mr")
    landing.report["runs"][0]["legs"][0]["peak_total_kn"]
    landing.trace.total            # (samples, legs) numpy array, N

    rows = touchdown.batch(campaign="dispersed-s2", samples=100, model="3d")
    rows.to_pandas()               # or polars.from_arrow(rows)

    skyhook = touchdown.Law(lambda s: s.c_max if s.stroke_rate > 0 else s.c_min)
    touchdown.land(model="1dof", scenario="S2", damper=skyhook)

Errors in the inputs raise ValueError with the message the command line
prints; an exception in a Python law stops the landing and comes back as
itself, with its traceback. Long calls release the GIL.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
import pyarrow as pa

from . import _touchdown
from ._touchdown import StrutState

__all__ = [
    "Law",
    "Landing",
    "StrutState",
    "Trace",
    "batch",
    "envelope",
    "land",
    "report",
    "table",
]
__version__ = _touchdown.__version__

#: The schema metadata key under which a returned table keeps its report.
REPORT_KEY = b"touchdown.report"


class Law:
    """A damper law written in Python.

    ``fn(state)`` is called at the start of every step of every strut, as
    the built-in laws are, with a :class:`StrutState` (``stroke`` m,
    ``stroke_rate`` m/s, ``body_rate`` m/s, ``time`` s, and the MR device's
    ``c_min`` and ``c_max`` N s/m for this strut). It returns a damping
    coefficient in N s/m (``returns="coefficient"``) or a strut force in N
    (``returns="force"``, turned into the coefficient that delivers it at
    the step's stroke rate). Either is clamped to ``[c_min, c_max]`` and
    goes through the MR device and its actuation lag, as every semi-active
    law's does. The same law lands in both models and both engines; it is
    reported under the name ``"custom"``.
    """

    def __init__(self, fn: Callable[[StrutState], float], returns: str = "coefficient"):
        if not callable(fn):
            raise TypeError(f"Law(fn): fn must be callable, got {type(fn).__name__}")
        if returns not in ("coefficient", "force"):
            raise ValueError(
                f'Law(returns={returns!r}): a law returns "coefficient" (N s/m) or "force" (N)'
            )
        self.fn = fn
        self.returns = returns

    def __repr__(self) -> str:
        return f"Law({getattr(self.fn, '__name__', self.fn)!r}, returns={self.returns!r})"


# The command line's sinks: a Python call returns its results instead.
_SINK_FLAGS = {"json", "csv", "output", "o"}


def _argv(flags: Mapping[str, Any]) -> List[str]:
    """Keyword arguments as the command line's flags."""
    argv: List[str] = []
    sets: List[str] = []
    for key, value in flags.items():
        if key in _SINK_FLAGS:
            raise ValueError(
                f"{key}=: the command line's output flag; from Python the result is returned"
            )
        if key == "set":
            items = value.items() if isinstance(value, Mapping) else (
                (item.split("=", 1) if isinstance(item, str) else item) for item in value
            )
            sets += [f"{k}={_text(v)}" for k, v in items]
            continue
        flag = "--" + key.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            argv.append(flag)
        elif isinstance(value, (list, tuple)):
            argv.append(f"{flag}={','.join(_text(v) for v in value)}")
        else:
            # --flag=value: a negative number is a value, not a flag.
            argv.append(f"{flag}={_text(value)}")
    # --set comes after the other flags, as on the command line.
    for item in sets:
        argv += ["--set", item]
    return argv


def _text(value: Any) -> str:
    """A value as the command line reads it: floats to every digit."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _laws(damper: Any) -> tuple:
    """`damper=` as (the --damper names, the Python law, whether it lands alone)."""
    if damper is None:
        return [], None, False
    items = list(damper) if isinstance(damper, (list, tuple)) else [damper]
    laws = [d for d in items if isinstance(d, Law)]
    names = [d for d in items if not isinstance(d, Law)]
    if len(laws) > 1:
        raise ValueError("damper=: at most one touchdown.Law in a call")
    for name in names:
        if not isinstance(name, str):
            raise TypeError(f"damper=: a law's name or a touchdown.Law, got {name!r}")
    law = (laws[0].fn, laws[0].returns) if laws else None
    return names, law, bool(laws) and not names


def _flags_with_laws(flags: Dict[str, Any], damper: Any) -> tuple:
    names, law, alone = _laws(damper)
    if names:
        flags["damper"] = names
    return _argv(flags), law, alone


def _campaign_flags(flags: Dict[str, Any], damper: Any, progress: bool) -> tuple:
    """A campaign's or envelope's flags. With a Python law it lands on one
    thread unless ``threads=`` says otherwise: the law's calls take the GIL
    one at a time, and two threads contending for it measured 1.1 to 2.1 s
    on 100 landings against a steady 1.45 s on one (law_cost.py)."""
    flags = dict(flags, quiet=not progress)
    items = damper if isinstance(damper, (list, tuple)) else [damper]
    if any(isinstance(d, Law) for d in items) and flags.get("threads") is None:
        flags["threads"] = 1
    return _flags_with_laws(flags, damper)


def _with_report(table: pa.Table, document: str) -> pa.Table:
    metadata = dict(table.schema.metadata or {})
    metadata[REPORT_KEY] = document.encode()
    return table.replace_schema_metadata(metadata)


def report(table: pa.Table) -> dict:
    """The report a returned table carries: the document ``--json`` prints
    (a campaign's summary, an envelope's edge and cells, Table 2)."""
    metadata = table.schema.metadata or {}
    if REPORT_KEY not in metadata:
        raise ValueError("this table was not returned by touchdown: it carries no report")
    return json.loads(metadata[REPORT_KEY])


def _column(table: pa.Table, name: str) -> np.ndarray:
    column = table.column(name)
    if column.num_chunks == 1:
        return column.chunk(0).to_numpy(zero_copy_only=False)
    return column.to_numpy()


@dataclass
class Trace:
    """One law's landing, sample by sample: ``time`` is (samples,), each
    per-leg series (samples, legs) in SI units (m, m/s, N s/m, N), the body's
    ``position`` and ``velocity`` (samples, 3) at its centre of mass, its
    ``orientation`` (samples, 4) as a unit quaternion (w, x, y, z) and
    ``tilt_deg``. The 1-DOF leg has one leg and no body pose (None).
    ``table`` is the whole long table, one row per leg per sample, under
    the names ``land --csv`` uses."""

    table: pa.Table
    legs: int
    time: np.ndarray
    stroke: np.ndarray
    stroke_rate: np.ndarray
    c: np.ndarray
    spring: np.ndarray
    total: np.ndarray
    ground_normal: np.ndarray
    friction: Optional[np.ndarray] = None
    side_load: Optional[np.ndarray] = None
    body_rate: Optional[np.ndarray] = None
    foot: Optional[np.ndarray] = None
    position: Optional[np.ndarray] = None
    velocity: Optional[np.ndarray] = None
    orientation: Optional[np.ndarray] = None
    tilt_deg: Optional[np.ndarray] = None

    @classmethod
    def _of(cls, table: pa.Table) -> "Trace":
        leg = _column(table, "leg")
        legs = int(leg.max()) + 1 if len(leg) else 1
        samples = table.num_rows // legs

        def per_leg(name: str) -> np.ndarray:
            return _column(table, name).reshape(samples, legs)

        def body(*names: str) -> np.ndarray:
            return np.stack([_column(table, n)[::legs] for n in names], axis=-1)

        trace = cls(
            table=table,
            legs=legs,
            time=_column(table, "t_s")[::legs],
            stroke=per_leg("stroke_m"),
            stroke_rate=per_leg("stroke_rate_mps"),
            c=per_leg("c_ns_per_m"),
            spring=per_leg("spring_n"),
            total=per_leg("total_n"),
            ground_normal=per_leg("ground_normal_n"),
        )
        if "com_x_m" in table.column_names:
            trace.friction = per_leg("friction_n")
            trace.side_load = per_leg("side_load_n")
            trace.body_rate = per_leg("body_rate_mps")
            trace.foot = np.stack(
                [per_leg(f"foot_{a}_m") for a in "xyz"], axis=-1
            )
            trace.position = body("com_x_m", "com_y_m", "com_z_m")
            trace.velocity = body("com_vx_mps", "com_vy_mps", "com_vz_mps")
            trace.orientation = body("q_w", "q_x", "q_y", "q_z")
            trace.tilt_deg = _column(table, "tilt_deg")[::legs]
        return trace


@dataclass
class Landing:
    """What :func:`land` returns: ``report`` is the document ``land --json``
    prints (a dict), ``traces`` each law's :class:`Trace` by its name
    (``"mr"``, ``"passive"``, ``"custom"``...), ``trace`` the first law's,
    ``recording`` the Rerun file written (None if none)."""

    report: dict
    traces: Dict[str, Trace]
    recording: Optional[str] = None
    trace: Trace = field(init=False)

    def __post_init__(self):
        self.trace = next(iter(self.traces.values()))


LawChoice = Union[str, Law, Sequence[Union[str, Law]], None]


def land(
    scenario: Optional[str] = None,
    vehicle: Optional[str] = None,
    *,
    damper: LawChoice = None,
    rrd: Optional[str] = None,
    spawn: bool = False,
    **flags: Any,
) -> Landing:
    """``touchdown land``: one scenario under one or more laws, 1-DOF or 3D.

    ``damper`` is a law's name (``"mr"``), a set (``"both"``, ``"all"``), a
    :class:`Law`, or a list of them (the Python law lands after the named
    ones). ``rrd="landing.rrd"`` records the landing for the Rerun viewer,
    ``spawn=True`` streams it to one; by default nothing is recorded. Every
    other flag of ``touchdown land --help`` is a keyword (``model="1dof"``,
    ``engine="reduced"``, ``tilt=10``, ``set={"gear.splay_deg": 12}``).
    """
    flags = dict(flags, scenario=scenario, vehicle=vehicle)
    if spawn:
        flags["spawn"] = True
    elif rrd is not None:
        flags["rrd"] = str(rrd)
    else:
        flags["no_rrd"] = True
    argv, law, alone = _flags_with_laws(flags, damper)
    document, traces, recording = _touchdown.land(argv, law, alone)
    return Landing(
        report=json.loads(document),
        traces={name: Trace._of(t) for name, t in traces},
        recording=recording,
    )


def batch(
    campaign: str,
    *,
    damper: LawChoice = None,
    progress: bool = False,
    **flags: Any,
) -> pa.Table:
    """``touchdown batch``: a Monte Carlo campaign's rows, one per sample per
    law, as a pyarrow Table with the columns of ``batch --arrow``; the
    summary ``batch --json`` prints is ``touchdown.report(rows)``.
    ``damper`` replaces the campaign's laws (a :class:`Law` among them
    lands too, on one thread unless ``threads=`` is given);
    ``progress=True`` draws the progress bar on a terminal."""
    argv, law, alone = _campaign_flags(dict(flags, campaign=campaign), damper, progress)
    document, rows = _touchdown.batch(argv, law, alone)
    return _with_report(rows, document)


def envelope(
    envelope: str,
    *,
    damper: LawChoice = None,
    progress: bool = False,
    **flags: Any,
) -> pa.Table:
    """``touchdown envelope``: the landing-stability envelope's rows (one per
    landing: the cell, the law, the outcome and its figures, as
    ``envelope --rows`` writes them) as a pyarrow Table; the report
    ``envelope --json`` prints (the edge) is ``touchdown.report(rows)``."""
    argv, law, alone = _campaign_flags(dict(flags, envelope=envelope), damper, progress)
    document, rows = _touchdown.envelope(argv, law, alone)
    return _with_report(rows, document)


def table(*, rrd: Optional[str] = None, **flags: Any) -> pa.Table:
    """``touchdown table``: the study's Table 2, a row per scenario with the
    columns of ``table --csv``; ``touchdown.report(t)`` is ``table --json``'s
    document (with each row's distance from the printed table)."""
    flags = dict(flags, rrd=None if rrd is None else str(rrd))
    document, rows = _touchdown.table(_argv(flags))
    return _with_report(rows, document)
