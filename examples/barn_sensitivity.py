"""How much BARN's ranking depends on the simulator's unknowns (docs/barn.md, "Sensitivity").

Runs the test protocol for each controller under the challenge's conditions with one condition
changed at a time: the drive's lag (tau_v = tau_omega = 0 / 0.1 / 0.3 s), its latency (0 / 1 / 2
control periods), the slip on turns (1.0 / 1.5), the skid's centre of rotation (0.05 m ahead, as
calibrated, vs an exact turn in place), the body (the Jackal's chassis and wheels vs the
0.267 m disc) and the laser's noise (1 mm vs 2 cm), and prints one Markdown row per condition and
controller (Avg Success, Avg Metric under both formulas, Avg Time), with whether the ranking of
the controllers by Avg Metric is the same as under the defaults.

    python examples/barn_sensitivity.py [--controllers tuned,move_base] [--runs 10] [--worlds test]

Each row is a full protocol (50 worlds x runs); a tuned controller runs with its own options.
"""
from __future__ import annotations

import argparse

from iaofc.sim import barn

#: (label, options on top of the defaults): one condition changed at a time.
CONDITIONS: list[tuple[str, dict]] = [
    ("defaults (lag 0.1 s, latency 1, slip 1.0, ICR 0.05 m, Jackal body, 1 mm)", {}),
    ("lag 0 s", {"tau_v": 0.0, "tau_omega": 0.0}),
    ("lag 0.3 s", {"tau_v": 0.3, "tau_omega": 0.3}),
    ("latency 0", {"latency": 0}),
    ("latency 2", {"latency": 2}),
    ("slip 1.5", {"slip": 1.5}),
    ("no skid drift (ICR 0)", {"icr_offset": 0.0}),
    ("disc body (0.267 m)", {"footprint": "disc"}),
    ("noise 2 cm", {"noise_m": 0.02}),
]


def options_for(name: str, change: dict) -> dict:
    """The controller's own options (a tuned one's) with one condition changed."""
    base = dict(barn.tuned_options(name)) if name in barn.TUNED_CONTROLLERS else {}
    o = {**base, **{k: v for k, v in change.items() if k != "noise_m"}}
    if "noise_m" in change:  # metres -> the simulator's units of ray_range
        ray_range = o.get("ray_range", 2.5)
        o["noise_sigma"] = change["noise_m"] / ray_range
    return o


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--controllers", default="tuned,move_base")
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--worlds", default="test")
    ap.add_argument("--threads", type=int, default=None)
    a = ap.parse_args()
    names = [n for n in a.controllers.split(",") if n]
    print(f"Conditions: {barn.conditions(barn.protocol_options())}\n")
    print("| condition | controller | Avg Success | Avg Metric | Avg Metric 4OT | Avg Time | same ranking |")
    print("|---|---|---|---|---|---|---|")
    reference: list[str] | None = None
    for label, change in CONDITIONS:
        scores = {}
        rows = []
        for n in names:
            r = barn.evaluate(barn.controller(n), worlds=a.worlds, runs=a.runs, progress=False,
                              threads=a.threads, **options_for(n, change))
            s = r.summary
            scores[n] = s["Avg Metric"]
            rows.append(f"| {label} | {n} | {s['Avg Success']:.3f} | {s['Avg Metric']:.4f} | "
                        f"{s['Avg Metric 4OT']:.4f} | {s['Avg Time']:.1f} | {{same}} |")
        ranking = sorted(names, key=lambda n: -scores[n])
        if reference is None:
            reference = ranking
        same = "yes" if ranking == reference else "no"
        for row in rows:
            print(row.format(same=same), flush=True)


if __name__ == "__main__":
    main()
