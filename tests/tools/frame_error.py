#!/usr/bin/env python3
"""The bytes of a coloured terminal frame and its error against the samples it shows.

    frame_error.py FRAME.txt SAMPLES.ppm COLS ROWS

FRAME.txt is what `rayterm render` or `chafa` wrote for a grid of COLS x ROWS cells;
SAMPLES.ppm (binary P6, 8-bit sRGB) holds the samples the frame was made from, an integer
number of samples per cell across and down (2x2 for quadrants, 2x3 for sextants).

Each cell is decoded to the colour a viewer sees at each of its samples: a symbol's ink
covers part of the cell, and a sample shows fg * c + bg * (1 - c), where c is the share of
the sample's area that the ink covers (0 or 1 for mosaic symbols that fit the sample grid;
fractions for eighth blocks, shades and box drawing). Geometry, on a 24 x 24 grid per cell
(24 divides into halves, thirds, quarters and eighths):
  U+2580..U+259F block elements as Unicode draws them (halves, eighths, quadrants, shades as
    uniform coverage of 1/4, 1/2, 3/4);
  U+1FB00..U+1FB3B sextants (2 x 3), U+2588 full block, space;
  U+2500..U+257F box drawing, approximately: each arm named in the character's name (LEFT,
    RIGHT, UP, DOWN; HORIZONTAL, VERTICAL) a stroke from the centre to the edge, 1/8 of the
    cell wide when LIGHT and 1/4 when HEAVY, half the ink when dashed. Real fonts differ; the
    script prints how many cells used such symbols so their weight can be judged.
Anything else is reported as unknown and decoded as its foreground over the whole cell.

SGR read: 0, 7 (inverse), 27, 39, 49, 38;2;r;g;b, 48;2;r;g;b, 38;5;n, 48;5;n; the default
colours are white on black, as rayterm's decoder takes them. Other escape sequences are
counted and ignored. The error is the RMS difference in 8-bit sRGB levels over all channels
of all samples, as `rayterm bench frames` measures it.
"""
import math
import re
import sys
import unicodedata

N = 24  # subcells per cell side
DEFAULT_FG = (255, 255, 255)
DEFAULT_BG = (0, 0, 0)


def read_ppm(path):
    data = open(path, "rb").read()
    fields = []
    pos = 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    pos += 1
    if fields[0] != b"P6" or int(fields[3]) != 255:
        raise SystemExit(f"{path}: not an 8-bit binary PPM")
    w, h = int(fields[1]), int(fields[2])
    px = data[pos:pos + 3 * w * h]
    return w, h, [tuple(px[3 * i:3 * i + 3]) for i in range(w * h)]


def rect(x0, y0, x1, y1, weight=1.0):
    """Ink on the subcells [x0, x1) x [y0, y1) of the 24 x 24 grid."""
    return [(x0, y0, x1, y1, weight)]


def block_element(cp):
    e = N // 8
    if cp == 0x2580:
        return rect(0, 0, N, N // 2)
    if 0x2581 <= cp <= 0x2588:  # lower 1/8 .. 8/8
        k = cp - 0x2580
        return rect(0, N - k * e, N, N)
    if 0x2589 <= cp <= 0x258F:  # left 7/8 .. 1/8
        k = 0x2590 - cp
        return rect(0, 0, k * e, N)
    if cp == 0x2590:
        return rect(N // 2, 0, N, N)
    if 0x2591 <= cp <= 0x2593:  # shades
        return rect(0, 0, N, N, (cp - 0x2590) / 4.0)
    if cp == 0x2594:
        return rect(0, 0, N, e)
    if cp == 0x2595:
        return rect(N - e, 0, N, N)
    quads = {0x2596: "3", 0x2597: "4", 0x2598: "1", 0x2599: "134", 0x259A: "14",
             0x259B: "123", 0x259C: "124", 0x259D: "2", 0x259E: "23", 0x259F: "234"}
    if cp in quads:
        h = N // 2
        where = {"1": (0, 0), "2": (h, 0), "3": (0, h), "4": (h, h)}
        out = []
        for q in quads[cp]:
            x, y = where[q]
            out += rect(x, y, x + h, y + h)
        return out
    return None


def sextant(cp):
    if not 0x1FB00 <= cp <= 0x1FB3B:
        return None
    # Masks 1..62 in order, without 21 (left half, U+258C) and 42 (right half, U+2590).
    masks = [m for m in range(1, 63) if m not in (21, 42)]
    mask = masks[cp - 0x1FB00]
    out = []
    for bit in range(6):
        if mask & (1 << bit):
            x, y = (bit % 2) * (N // 2), (bit // 2) * (N // 3)
            out += rect(x, y, x + N // 2, y + N // 3)
    return out


def box_drawing(cp):
    if not 0x2500 <= cp <= 0x257F:
        return None
    name = unicodedata.name(chr(cp), "")
    words = name.replace("BOX DRAWINGS ", "").split()
    dashed = "DASH" in words
    arms = {}
    weight = "LIGHT"
    for w in words:
        if w in ("LIGHT", "HEAVY", "DOUBLE"):
            weight = w
        elif w in ("LEFT", "RIGHT", "UP", "DOWN"):
            arms[w] = weight
        elif w == "HORIZONTAL":
            arms["LEFT"] = arms["RIGHT"] = weight
        elif w == "VERTICAL":
            arms["UP"] = arms["DOWN"] = weight
    # A weight named after the arms ("UP LIGHT AND LEFT HEAVY") applies to the arm before it.
    for i, w in enumerate(words):
        if w in ("LIGHT", "HEAVY") and i > 0 and words[i - 1] in arms:
            arms[words[i - 1]] = w
    out = []
    c = N // 2
    for arm, wgt in arms.items():
        half = (N // 16) if wgt == "LIGHT" else (N // 8)  # stroke 1/8 or 1/4 of the cell
        ink = 0.5 if dashed else 1.0
        if arm == "LEFT":
            out += rect(0, c - half, c + half, c + half, ink)
        elif arm == "RIGHT":
            out += rect(c - half, c - half, N, c + half, ink)
        elif arm == "UP":
            out += rect(c - half, 0, c + half, c + half, ink)
        elif arm == "DOWN":
            out += rect(c - half, c - half, c + half, N, ink)
    return out


def coverage(glyph):
    """The ink of a glyph as a 24 x 24 grid of weights, and its kind."""
    cp = ord(glyph)
    if glyph == " ":
        shapes, kind = [], "mosaic"
    elif (s := block_element(cp)) is not None:
        shapes, kind = s, "mosaic"
    elif (s := sextant(cp)) is not None:
        shapes, kind = s, "mosaic"
    elif (s := box_drawing(cp)) is not None:
        shapes, kind = s, "box drawing"
    else:
        shapes, kind = rect(0, 0, N, N), "unknown"
    grid = [[0.0] * N for _ in range(N)]
    for x0, y0, x1, y1, w in shapes:
        for y in range(y0, y1):
            for x in range(x0, x1):
                grid[y][x] = max(grid[y][x], w)
    return grid, kind


def parse(text, cols, rows):
    """Cells (glyph, fg, bg) row by row, and counts of what was seen."""
    cells = [[(" ", DEFAULT_FG, DEFAULT_BG)] * cols for _ in range(rows)]
    fg, bg, inverse = None, None, False
    row, col = 0, 0
    ignored = {}
    pos = 0
    token = re.compile(r"\x1b\[([0-9;?]*)([A-Za-z])|\x1b.|\r|\n|.", re.S)
    while pos < len(text):
        m = token.match(text, pos)
        pos = m.end()
        t = m.group(0)
        if m.group(2) == "m":
            p = [int(x) if x else 0 for x in m.group(1).split(";")]
            i = 0
            while i < len(p):
                n = p[i]
                if n == 0:
                    fg, bg, inverse = None, None, False
                elif n == 7:
                    inverse = True
                elif n == 27:
                    inverse = False
                elif n == 39:
                    fg = None
                elif n == 49:
                    bg = None
                elif n in (38, 48) and p[i + 1] == 2:
                    c = tuple(p[i + 2:i + 5])
                    fg, bg = (c, bg) if n == 38 else (fg, c)
                    i += 4
                elif n in (38, 48) and p[i + 1] == 5:
                    c = ansi256(p[i + 2])
                    fg, bg = (c, bg) if n == 38 else (fg, c)
                    i += 2
                else:
                    ignored[f"SGR {n}"] = ignored.get(f"SGR {n}", 0) + 1
                i += 1
        elif t.startswith("\x1b"):
            ignored[t] = ignored.get(t, 0) + 1
        elif t == "\n":
            row, col = row + 1, 0
        elif t == "\r":
            col = 0
        else:
            if row < rows and col < cols:
                f = fg if fg is not None else DEFAULT_FG
                b = bg if bg is not None else DEFAULT_BG
                cells[row][col] = (t, b, f) if inverse else (t, f, b)
            col += 1
    return cells, ignored


def ansi256(n):
    if n >= 232:
        v = 8 + 10 * (n - 232)
        return (v, v, v)
    if n >= 16:
        levels = (0, 95, 135, 175, 215, 255)
        n -= 16
        return (levels[n // 36], levels[n // 6 % 6], levels[n % 6])
    raise SystemExit(f"palette index {n} (0..15) is not decoded")


def main():
    if len(sys.argv) != 5:
        raise SystemExit(__doc__)
    frame_path, ppm_path, cols, rows = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    raw = open(frame_path, "rb").read()
    w, h, px = read_ppm(ppm_path)
    if w % cols or h % rows:
        raise SystemExit(f"{w}x{h} samples do not divide into {cols}x{rows} cells")
    sx, sy = w // cols, h // rows
    cells, ignored = parse(raw.decode("utf-8"), cols, rows)
    kinds = {}
    cache = {}
    total = 0.0
    for row in range(rows):
        for col in range(cols):
            glyph, fg, bg = cells[row][col]
            if glyph not in cache:
                cache[glyph] = coverage(glyph)
            grid, kind = cache[glyph]
            kinds[kind] = kinds.get(kind, 0) + 1
            for j in range(sy):
                for i in range(sx):
                    ys = range(j * N // sy, (j + 1) * N // sy)
                    xs = range(i * N // sx, (i + 1) * N // sx)
                    c = sum(grid[y][x] for y in ys for x in xs) / (len(ys) * len(xs))
                    want = px[(row * sy + j) * w + col * sx + i]
                    for k in range(3):
                        shown = c * fg[k] + (1.0 - c) * bg[k]
                        total += (shown - want[k]) ** 2
    rms = math.sqrt(total / (3 * w * h))
    symbols = ", ".join(f"{k} {v}" for k, v in sorted(kinds.items()))
    extra = ", ".join(f"{k!r} x{v}" for k, v in ignored.items()) or "none"
    print(f"bytes {len(raw)}  rms {rms:.3f}  cells: {symbols}  ignored: {extra}")


if __name__ == "__main__":
    main()
