#!/usr/bin/env python3
"""What taking a batch's free fall in closed form (pour.skip_free_fall) changes in the batch-filled
figures: the Fig. 2 and Fig. 3 tables of two `compare paper` results directories, one run with
--full-fall and one without, side by side, with the difference in units of its standard error.

    scripts/free_fall_effect.py FULL_FALL_RESULTS SKIPPED_RESULTS

Each directory holds fig2/table.md and fig3/table.md as `compare paper` writes them. Prints a
markdown table; a difference is within the seeds' scatter when it is below about 2 combined
standard errors (sqrt(se_full^2 + se_skipped^2)).
"""
import math
import re
import sys
from pathlib import Path

COLUMNS = [
    ("M_app/M_fill", "M_app/M_fill at full fill"),
    ("first batch M_app/M_fill", "first batch"),
    ("peak M_app/M_fill (batches)", "peak among the batches"),
    ("Janssen l/R (M_app fit)", "Janssen l/R"),
]
VALUE = re.compile(r"^\s*([-+0-9.eE]+)\s*\+-\s*([-+0-9.eE]+)")


def read_table(path):
    """Rows of a compare paper table.md, keyed by (mu_w, d), as {column: cell text}."""
    lines = [line for line in Path(path).read_text().splitlines() if line.startswith("|")]
    if len(lines) < 3:
        sys.exit(f"free_fall_effect: {path} holds no table")
    header = [cell.strip() for cell in lines[0].strip("|").split("|")]
    rows = {}
    for line in lines[2:]:
        cells = dict(zip(header, (cell.strip() for cell in line.strip("|").split("|"))))
        rows[(cells["mu_w"], cells["d"])] = cells
    return rows


def value(cell):
    match = VALUE.match(cell or "")
    return (float(match.group(1)), float(match.group(2))) if match else None


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    full_dir, skipped_dir = Path(argv[1]), Path(argv[2])
    print("| figure | mu_w | d | quantity | full fall | free fall skipped | difference | in standard errors |")
    print("|---|---|---|---|---|---|---|---|")
    largest = 0.0
    for figure in ("fig2", "fig3"):
        full = read_table(full_dir / figure / "table.md")
        skipped = read_table(skipped_dir / figure / "table.md")
        for key in full:
            if key not in skipped:
                continue
            for column, name in COLUMNS:
                a, b = value(full[key].get(column)), value(skipped[key].get(column))
                if a is None or b is None:
                    continue
                se = math.hypot(a[1], b[1])
                diff = b[0] - a[0]
                ratio = abs(diff) / se if se > 0 else float("inf")
                largest = max(largest, ratio)
                print(f"| {figure[3:]} | {key[0]} | {key[1]} | {name} | {a[0]:.3f} ± {a[1]:.3f} | "
                      f"{b[0]:.3f} ± {b[1]:.3f} | {diff:+.3f} ± {se:.3f} | {ratio:.1f} |")
            rest_a, rest_b = full[key].get("batches at rest"), skipped[key].get("batches at rest")
            if rest_a and rest_b:
                print(f"| {figure[3:]} | {key[0]} | {key[1]} | batches at rest | {rest_a} | {rest_b} | | |")
    print(f"\nLargest difference: {largest:.1f} standard errors.")


if __name__ == "__main__":
    main(sys.argv)
