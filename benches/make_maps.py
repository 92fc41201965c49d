#!/usr/bin/env python3
"""Makes the larger benchmark maps from office_1000 by nearest-neighbour resampling.

    python3 benches/make_maps.py ../shared/golden/thinning/office_1000.in.pgm OUT_DIR

writes OUT_DIR/office_1500.pgm (1500 x 1500) and OUT_DIR/office_1674x1006.pgm. Target cell
(col, row) of a W x H map takes source cell ((2 col + 1) w // (2 W), (2 row + 1) h // (2 H)), the
source cell under its centre: integer arithmetic, so the maps are the same on every machine (and
the same rule as `office()` in benches/thinning.rs). Corridors and rooms keep their layout and grow
by the scale factor; the map's one-cell border of walls stays a border.
"""
import pathlib
import sys

SIZES = [(1500, 1500), (1674, 1006)]


def read_p5(path):
    data = path.read_bytes()
    tokens, pos = [], 2
    if data[:2] != b"P5":
        sys.exit(f"{path}: not a binary PGM (P5)")
    while len(tokens) < 3:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        tokens.append(int(data[pos:end]))
        pos = end
    width, height, maxval = tokens
    if maxval > 255:
        sys.exit(f"{path}: 16-bit PGM, expected 8-bit")
    pixels = data[pos + 1:pos + 1 + width * height]
    if len(pixels) != width * height:
        sys.exit(f"{path}: pixel data truncated")
    return width, height, pixels


def resample(width, height, pixels, new_width, new_height):
    cols = [(2 * c + 1) * width // (2 * new_width) for c in range(new_width)]
    out = bytearray()
    for r in range(new_height):
        source_row = (2 * r + 1) * height // (2 * new_height)
        row = pixels[source_row * width:(source_row + 1) * width]
        out += bytes(row[c] for c in cols)
    return bytes(out)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    source, out_dir = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    width, height, pixels = read_p5(source)
    out_dir.mkdir(parents=True, exist_ok=True)
    for new_width, new_height in SIZES:
        name = (f"office_{new_width}.pgm" if new_width == new_height
                else f"office_{new_width}x{new_height}.pgm")
        body = resample(width, height, pixels, new_width, new_height)
        (out_dir / name).write_bytes(b"P5\n%d %d\n255\n" % (new_width, new_height) + body)
        print(out_dir / name)


if __name__ == "__main__":
    main()
