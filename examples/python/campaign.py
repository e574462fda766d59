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

    # One panel per law on shared bins: overlaid histograms hide each other.
    names = (("passive", "passive", "#2878dc"), ("mr", "MR two-state skyhook", "#e6781e"),
             ("custom", "continuous skyhook in Python", "#d62778"))
    peaks_kn = {name: frame.loc[frame["damper"] == name, "peak_total_n"] / 1e3 for name, _, _ in names}
    low = min(p.min() for p in peaks_kn.values())
    high = max(p.max() for p in peaks_kn.values())
    bins = [low + (high - low) * i / 30 for i in range(31)]
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 6), sharex=True, sharey=True)
    for ax, (name, label, colour) in zip(axes, names):
        peaks = peaks_kn[name]
        ax.hist(peaks, bins=bins, color=colour, alpha=0.8)
        ax.axvline(peaks.quantile(0.99), color="black", linestyle="--", linewidth=1)
        ax.set_title(f"{label}: p50 {peaks.median():.0f} kN, p99 {peaks.quantile(0.99):.0f} kN (dashed)",
                     fontsize=10, loc="left")
        ax.set_ylabel("landings")
    ax = axes[-1]
    ax.set_xlabel("peak total strut force per landing (kN)")
    fig.suptitle(f"dispersed-s2, {args.samples} samples in 3D (reduced engine)")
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
