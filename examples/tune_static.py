"""Tune the paper's Table 1 controller on both static maps with IAO and look at the result.

    python examples/tune_static.py [--checkpoint run.ckpt]

Ctrl-C stops the run and keeps the best controller so far; run again with the same
--checkpoint to continue exactly where it stopped.
"""
from __future__ import annotations

import argparse

import iaofc
from iaofc.fuzzy import paper_controller
from iaofc.reproduce.figures import plot_paths
from iaofc.tuning import _inputs
from iaofc._io import atomic_savefig


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--checkpoint", default=None)
    ap.add_argument("--pop-size", type=int, default=30)
    ap.add_argument("--max-iter", type=int, default=40)
    a = ap.parse_args()
    result = iaofc.tune(paper_controller(1), ["static-simple", "static-complex"], method="IAO",
                        pop_size=a.pop_size, max_iter=a.max_iter, seed=0, checkpoint=a.checkpoint)
    print(result.summary())
    print(result.table_markdown())
    result.save_controller("tuned_static.fis")
    result.save("tuned_static.json")
    traces = {"Table 1": _inputs.run_episode(paper_controller(1), "static-complex")[1],
              "tuned": _inputs.run_episode(result.controller, "static-complex")[1]}
    atomic_savefig(plot_paths("static-complex", traces, title="Table 1 vs tuned"), "tuned_static.png")
    print("wrote tuned_static.fis, tuned_static.json, tuned_static.png")


if __name__ == "__main__":
    main()
