#!/usr/bin/env bash
# The path tracer's figures for the README and chapter 1.5: each scene under several
# estimators, side by side, each panel labelled with its estimator, samples per pixel
# and render time. Needs Python 3 with Pillow ≥ 10.1 (`pip install pillow`) for the montage.
# Usage: scripts/pathtracer-figures.sh [OUT_DIR]   (default docs/src/figures)
set -euo pipefail
out=${1:-docs/src/figures}
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cargo build --release --example pathtracer
pt=target/release/examples/pathtracer

# render NAME ARGS...: renders to $tmp/NAME.png and records "label|seconds" for it.
render() {
    local name=$1
    shift
    local line
    line=$("$pt" "$@" --out "$tmp/$name.png" | head -1)
    # "<scene> W×H, N spp, <Strategy> strategy, <Sampler> sampler, T threads: S s, …"
    local spp strategy sampler secs
    spp=$(grep -oE "[0-9]+ spp" <<<"$line")
    strategy=$(grep -oE "[A-Za-z]+ strategy" <<<"$line" | cut -d' ' -f1)
    sampler=$(grep -oE "[A-Za-z]+ sampler" <<<"$line" | cut -d' ' -f1)
    secs=$(grep -oE ": [0-9.]+ s" <<<"$line" | grep -oE "[0-9.]+")
    case $strategy in
        Bsdf) strategy="BSDF sampling" ;;
        Light) strategy="light sampling" ;;
        Mis) strategy="MIS" ;;
        Smallpt) strategy="smallpt's estimator" ;;
    esac
    echo "$strategy, ${sampler,,}, $spp, ${secs} s on 2 cores" > "$tmp/$name.label"
}

for s in bsdf light mis; do render "cornell-$s" --scene cornell --width 256 --height 256 --spp 32 --strategy "$s"; done
for s in bsdf light mis; do render "veach-$s" --scene veach --width 384 --height 256 --spp 32 --strategy "$s"; done
render smallpt-smallpt --scene smallpt --width 400 --height 300 --spp 64 --strategy smallpt --sampler independent
render smallpt-mis --scene smallpt --width 400 --height 300 --spp 64 --strategy mis

python3 - "$tmp" "$out" <<'PY'
import sys
from PIL import Image, ImageDraw, ImageFont
tmp, out = sys.argv[1], sys.argv[2]
font = ImageFont.load_default(size=13)
def montage(names, path):
    panels = [Image.open(f"{tmp}/{n}.png").convert("RGB") for n in names]
    labels = [open(f"{tmp}/{n}.label").read().strip() for n in names]
    gap = 4
    w = sum(p.width for p in panels) + gap * (len(panels) - 1)
    h = max(p.height for p in panels)
    sheet = Image.new("RGB", (w, h), "white")
    x = 0
    for p, label in zip(panels, labels):
        d = ImageDraw.Draw(p)
        box = d.textbbox((0, 0), label, font=font)
        d.rectangle((0, p.height - box[3] - 8, box[2] + 8, p.height), fill=(0, 0, 0))
        d.text((4, p.height - box[3] - 4), label, fill=(255, 255, 255), font=font)
        sheet.paste(p, (x, 0))
        x += p.width + gap
    sheet.save(path, optimize=True)
montage(["cornell-bsdf", "cornell-light", "cornell-mis"], f"{out}/pathtracer_cornell.png")
montage(["veach-bsdf", "veach-light", "veach-mis"], f"{out}/pathtracer_veach.png")
montage(["smallpt-smallpt", "smallpt-mis"], f"{out}/pathtracer_smallpt.png")
PY
echo "wrote $out/pathtracer_cornell.png, pathtracer_veach.png, pathtracer_smallpt.png"
