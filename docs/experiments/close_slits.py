"""Closes one-cell gaps of the free space in a run's map.pgm before `thinmap thin` (an
experiment of docs/findings.md, "Stability under a shift"; not a stage of thinmap).

    python3 close_slits.py RUN_DIR OUT_DIR [--no-opposite] [--repeat N]
    thinmap thin OUT_DIR/map.yaml OUT_DIR/thin.pgm --geojson OUT_DIR/thin.geojson

A free cell is made unknown (205) where free space would pass between non-free cells in one
cell: its two 4-neighbours towards a diagonal are not free and that diagonal cell is free (a
pinch the 8-connected skeleton slips through), or (unless --no-opposite) two opposite
neighbours, across a row, a column or a diagonal, are not free (a slit). Needs numpy and Pillow.
"""

import argparse
import os
import shutil

import numpy as np
from PIL import Image

FREE, UNKNOWN = 254, 205


def close_slits(cells, opposite, repeat):
    for _ in range(repeat):
        blocked = cells != FREE
        height, width = blocked.shape
        padded = np.pad(blocked, 1, constant_values=False)

        def at(dr, dc):
            return padded[1 + dr : 1 + dr + height, 1 + dc : 1 + dc + width]

        fill = np.zeros_like(blocked)
        for dr in (-1, 1):
            for dc in (-1, 1):
                fill |= at(dr, 0) & at(0, dc) & ~at(dr, dc)
        if opposite:
            for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
                fill |= at(-dr, -dc) & at(dr, dc)
        closed = ~blocked & fill
        if not closed.any():
            break
        cells[closed] = UNKNOWN
    return cells


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run_dir")
    parser.add_argument("out_dir")
    parser.add_argument("--no-opposite", action="store_true")
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    shutil.copy(os.path.join(args.run_dir, "map.yaml"), args.out_dir)
    cells = np.array(Image.open(os.path.join(args.run_dir, "map.pgm"))).copy()
    cells = close_slits(cells, not args.no_opposite, args.repeat)
    Image.fromarray(cells).save(os.path.join(args.out_dir, "map.pgm"))


if __name__ == "__main__":
    main()
