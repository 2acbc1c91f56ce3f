#!/usr/bin/env python3
"""Side-by-side panels, each labelled inside its lower-left corner (white on black).

Usage: montage.py OUT.png PANEL.png LABEL [PANEL.png LABEL ...]
Needs Pillow >= 10.1 (`pip install pillow`), for ImageFont.load_default(size=...).
"""
import sys
from PIL import Image, ImageDraw, ImageFont


def montage(out, panels_and_labels, gap=4, size=13):
    font = ImageFont.load_default(size=size)
    panels = []
    for path, label in panels_and_labels:
        p = Image.open(path).convert("RGB")
        d = ImageDraw.Draw(p)
        box = d.textbbox((0, 0), label, font=font)
        d.rectangle((0, p.height - box[3] - 8, box[2] + 8, p.height), fill=(0, 0, 0))
        d.text((4, p.height - box[3] - 4), label, fill=(255, 255, 255), font=font)
        panels.append(p)
    w = sum(p.width for p in panels) + gap * (len(panels) - 1)
    sheet = Image.new("RGB", (w, max(p.height for p in panels)), "white")
    x = 0
    for p in panels:
        sheet.paste(p, (x, 0))
        x += p.width + gap
    sheet.save(out, optimize=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) < 3 or len(args) % 2 != 1:
        sys.exit(__doc__)
    montage(args[0], list(zip(args[1::2], args[2::2])))
