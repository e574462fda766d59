"""What a damper law written in Python costs per landing, against the
built-in law it rewrites, measured in the same process (medians of
interleaved rounds: CPU time of this process for single landings, wall
time for a campaign).

    python python/benches/law_cost.py [--rounds 7]
"""

import argparse
import statistics
import time

import touchdown


def skyhook(state):
    return state.c_max if state.stroke_rate > 0.0 else state.c_min


CASES = [
    ("1-DOF, S2", dict(model="1dof", scenario="S2")),
    ("3D reduced, booster, 4 legs, tilt 10", dict(engine="reduced", tilt=10)),
    ("3D Rapier, booster, 4 legs, tilt 10", dict(engine="rapier", tilt=10)),
]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--rounds", type=int, default=7)
    rounds = p.parse_args().rounds
    law = touchdown.Law(skyhook)
    print("| landing | calls | built-in mr ms | Python skyhook ms | ratio | per call us |")
    print("|---|---|---|---|---|---|")
    for name, kwargs in CASES:
        times = {"mr": [], "custom": []}
        calls = [0]

        def counted(state):
            calls[0] += 1
            return skyhook(state)

        touchdown.land(damper=touchdown.Law(counted), **kwargs)
        calls = calls[0]
        for _ in range(rounds):
            for key, damper in (("mr", "mr"), ("custom", law)):
                start = time.process_time()
                touchdown.land(damper=damper, **kwargs)
                times[key].append(time.process_time() - start)
        built_in, python = (statistics.median(times[k]) for k in ("mr", "custom"))
        per_call = (python - built_in) / calls * 1e6
        print(f"| {name} | {calls:,} | {built_in * 1e3:.2f} | {python * 1e3:.2f} | {python / built_in:.2f}x | {per_call:.2f} |")

    # A campaign: the calls take the GIL one at a time while the rest of
    # each landing runs on the campaign's threads, so wall time is the cost.
    print()
    print("| campaign (dispersed-s2, 100 samples, 3D reduced) | built-in mr s | Python skyhook s | ratio |")
    print("|---|---|---|---|")
    for threads in (1, 2):
        times = {"mr": [], "custom": []}
        for _ in range(max(rounds // 2, 1)):
            for key, damper in (("mr", "mr"), ("custom", law)):
                start = time.perf_counter()
                touchdown.batch(campaign="dispersed-s2", samples=100, model="3d",
                                engine="reduced", damper=damper, threads=threads)
                times[key].append(time.perf_counter() - start)
        built_in, python = (statistics.median(times[k]) for k in ("mr", "custom"))
        print(f"| {threads} thread{'s' if threads > 1 else ''} | {built_in:.2f} | {python:.2f} | {python / built_in:.2f}x |")


if __name__ == "__main__":
    main()
