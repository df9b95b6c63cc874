"""Static navigation: the paper's Table 1 / Table 7 IT2 controllers, the type-1 Table 1
controller and the DWA / APF baselines on static-simple and static-complex.

    python examples/navigate_static.py [--out out/sim]

Writes <map>_paths.png (paper Figs 16a/b, 18), <map>_trace.png (Fig 16c/d) and
static_metrics.csv/json into --out.
"""
import argparse

from iaofc.reproduce.navigation import run_static


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/sim", help="output folder (default out/sim)")
    args = ap.parse_args()
    for path in run_static(args.out, progress=lambda name: print(f"running {name} ...")):
        print(path)


if __name__ == "__main__":
    main()
