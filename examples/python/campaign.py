"""A small campaign from Python, as a notebook would run it.

Lands the dispersed S2 campaign in 3D under the MR and the passive law and
a continuous skyhook written here in Python, plots each law's peak strut
force histogram with matplotlib, and writes one landing for the Rerun
viewer (opened in it when ``--spawn`` is given).

    pip install ./python matplotlib
    python examples/python/campaign.py [--samples 200] [--out docs/python-campaign.png] [--spawn]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import touchdown  # noqa: E402


def continuous_skyhook(state):
    """c = c_sky v_body / v_stroke while both compress, clipped by the device."""
    if state.stroke_rate <= 0.0 or state.body_rate <= 0.0:
        return state.c_min
    return 0.8 * state.c_max * state.body_rate / state.stroke_rate


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--samples", type=int, default=200)
    p.add_argument("--out", default="python-campaign.png")
    p.add_argument("--rrd", default="python-landing.rrd")
    p.add_argument("--spawn", action="store_true", help="open the landing in the Rerun viewer")
    args = p.parse_args()

    law = touchdown.Law(continuous_skyhook)
    rows = touchdown.batch(
        campaign="dispersed-s2", samples=args.samples, model="3d", engine="reduced",
        damper=["mr", "passive", law], progress=True,
    )
    frame = rows.to_pandas()
    summary = touchdown.report(rows)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, colour in (("passive", "#2878dc"), ("mr", "#e6781e"), ("custom", "#d62778")):
        peaks = frame.loc[frame["damper"] == name, "peak_total_n"] / 1e3
        ax.hist(peaks, bins=30, alpha=0.6, color=colour,
                label=f"{name} (p99 {peaks.quantile(0.99):.0f} kN)")
    ax.set_xlabel("peak strut force (kN)")
    ax.set_ylabel("landings")
    ax.set_title(f"dispersed-s2, {args.samples} samples in 3D: peak total strut force per landing")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")
    for row in summary["dampers"]:
        spread = row["peak_total_n"]
        print(f"{row['damper']:>8}: peak total p50 {spread['p50'] / 1e3:.1f} kN, "
              f"p99 {spread['p99'] / 1e3:.1f} kN over {row['landings']} landings")

    # One landing, recorded for the viewer: the tilted booster under the
    # three laws side by side.
    landing = touchdown.land(
        vehicle="booster", legs=4, tilt=10, damper=["mr", "passive", law],
        spawn=args.spawn, rrd=None if args.spawn else args.rrd,
    )
    if landing.recording:
        print(f"recording: {landing.recording}  (open it with: rerun {landing.recording})")


if __name__ == "__main__":
    main()
