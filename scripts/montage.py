#!/usr/bin/env python3
"""Panels side by side (or in a grid), each labelled inside its lower-left corner (white
on black).

Usage: montage.py [--columns N] [--scale S] [--font PX] OUT.png PANEL.png LABEL [PANEL.png LABEL ...]
--columns N puts N panels per row (default: all in one row); --scale S enlarges each
panel S times, pixel for pixel, so that small renders and their labels read at the
page's width (the book shows figures 750 px wide: a label of 13 px on a sheet of at
most ~780 px stays ≥ 12 px there; --font sets the labels' size for wider sheets). Needs Pillow >= 10.1 (`pip install pillow`), for
ImageFont.load_default(size=...).
"""
import sys
from PIL import Image, ImageDraw, ImageFont


def montage(out, panels_and_labels, gap=4, size=13, columns=None, scale=1):
    font = ImageFont.load_default(size=size)
    panels = []
    for path, label in panels_and_labels:
        p = Image.open(path).convert("RGB")
        if scale != 1:
            p = p.resize((p.width * scale, p.height * scale), Image.NEAREST)
        d = ImageDraw.Draw(p)
        box = d.textbbox((0, 0), label, font=font)
        d.rectangle((0, p.height - box[3] - 8, box[2] + 8, p.height), fill=(0, 0, 0))
        d.text((4, p.height - box[3] - 4), label, fill=(255, 255, 255), font=font)
        panels.append(p)
    columns = columns or len(panels)
    rows = [panels[i:i + columns] for i in range(0, len(panels), columns)]
    w = max(sum(p.width for p in row) + gap * (len(row) - 1) for row in rows)
    h = sum(max(p.height for p in row) for row in rows) + gap * (len(rows) - 1)
    sheet = Image.new("RGB", (w, h), "white")
    y = 0
    for row in rows:
        x = 0
        for p in row:
            sheet.paste(p, (x, y))
            x += p.width + gap
        y += max(p.height for p in row) + gap
    sheet.save(out, optimize=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    options = {"--columns": None, "--scale": 1, "--font": 13}
    while args and args[0] in options:
        options[args[0]] = int(args[1])
        args = args[2:]
    if len(args) < 3 or len(args) % 2 != 1:
        sys.exit(__doc__)
    montage(args[0], list(zip(args[1::2], args[2::2])), columns=options["--columns"], scale=options["--scale"], size=options["--font"])
