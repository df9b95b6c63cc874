"""The paper's IT2 fuzzy controller (Tables 1, 2 and 7) on a few representative situations.

Prints Steer for the Table 1 (initial) and Table 7 (tuned, as printed) controllers, and writes
the MF figures (like the paper's Figures 6 and 15) and an output-aggregation figure.

    python examples/paper_controller.py --out out/fuzzy
"""
import argparse

from iaofc.reproduce.controller import run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/fuzzy", help="output directory (default out/fuzzy)")
    args = ap.parse_args()
    run(args.out)


if __name__ == "__main__":
    main()
