"""Benchmark of blended fittings: a blended tee against the same tee sharp (target ≤ 2×).

    python benchmarks/blends.py            # best of 5
    python benchmarks/blends.py --quick    # best of 2

Both are built with the full check, in this process, alternating, so the ratio is meaningful on
a shared machine. Prints a Markdown table with the machine's description.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import yaml
from bridge import best_of
from sections import machine

import tubejoin
from tubejoin.spec import parse_spec

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    repeat = 2 if parser.parse_args().quick else 5
    print(f"Machine: {machine()}\n")
    print("| fitting | sharp | blended | blended / sharp |")
    print("|---|---|---|---|")
    for name in ("tee-blended", "wye-blended"):
        data = yaml.safe_load((SAMPLES / f"{name}.yaml").read_text())
        sharp, blended = (parse_spec({**data, "blend": value}) for value in (0, data["blend"]))
        tubejoin.build(blended)  # imports and first-call costs out of the way
        times = [
            best_of(repeat, lambda spec=spec: tubejoin.build(spec)) for spec in (sharp, blended)
        ]
        print(
            f"| {name} (blend {data['blend']}) | {times[0] * 1e3:.0f} ms | {times[1] * 1e3:.0f} ms"
            f" | {times[1] / times[0]:.2f}× (target ≤ 2×) |"
        )


if __name__ == "__main__":
    main()
