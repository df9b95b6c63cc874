"""Dynamic navigation: the same controllers on the dynamic map, where a 40 x 20 car drives
across the robot's path at 20 units/s.

    python examples/navigate_dynamic.py [--out out/sim] [--no-gif]

Writes dynamic_paths.png (paper Figs 17a, 19), dynamic_track.png (the car's track and
who-was-where marks), dynamic_trace.png (Fig 17c), dynamic_episode.gif and
dynamic_metrics.csv/json into --out.
"""
import argparse

from iaofc.reproduce.navigation import run_dynamic


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/sim", help="output folder (default out/sim)")
    ap.add_argument("--no-gif", action="store_true", help="skip the animation")
    args = ap.parse_args()
    for path in run_dynamic(args.out, gif=not args.no_gif, progress=lambda name: print(f"running {name} ...")):
        print(path)


if __name__ == "__main__":
    main()
