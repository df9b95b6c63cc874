"""Tune the paper's Table 1 controller on both static maps with IAO and look at the result.

    python examples/tune_static.py [--out out/tune_static] [--checkpoint run.ckpt]

Uses the quick profile's budget by default (population 10, 8 iterations; the paper's is
--pop-size 50 --max-iter 100).

Ctrl-C stops the run and keeps the best controller so far; run again with the same
--checkpoint to continue exactly where it stopped.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import iaofc
from iaofc.fuzzy import paper_controller
from iaofc.reproduce.figures import plot_paths
from iaofc.reproduce.paths import PROFILES
from iaofc._io import atomic_savefig


def main() -> None:
    quick = PROFILES["quick"]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/tune_static", help="output folder (default out/tune_static)")
    ap.add_argument("--checkpoint", default=None, help="checkpoint file (default: none)")
    ap.add_argument("--pop-size", type=int, default=quick.pop_size,
                    help=f"population (default {quick.pop_size}, the quick profile's)")
    ap.add_argument("--max-iter", type=int, default=quick.max_iter,
                    help=f"iterations (default {quick.max_iter}, the quick profile's)")
    a = ap.parse_args()
    out = Path(a.out)
    result = iaofc.tune(paper_controller(1), ["static-simple", "static-complex"], method="IAO",
                        pop_size=a.pop_size, max_iter=a.max_iter, seed=0, checkpoint=a.checkpoint)
    print(result.summary())
    print(result.table_markdown())
    result.save_controller(out / "tuned_static.fis")
    result.save(out / "tuned_static.json")
    traces = {"Table 1": iaofc.sim.run_episode("static-complex", paper_controller(1), trace=True),
              "tuned": iaofc.sim.run_episode("static-complex", result.controller, trace=True)}
    atomic_savefig(plot_paths("static-complex", traces, title="Table 1 vs tuned"), out / "tuned_static.png")
    print(f"wrote {out}/tuned_static.fis, tuned_static.json, tuned_static.png")


if __name__ == "__main__":
    main()
