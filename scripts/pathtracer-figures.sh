#!/usr/bin/env bash
# The path tracer's figures for the README and chapter 1.5: each scene under several
# estimators, side by side, each panel labelled with its estimator, sampler and samples
# per pixel. No times: they are the machine's (the book's appendix "Measurements" has
# them), and the pictures are the same on any machine. Needs Python 3 with Pillow ≥ 10.1 (`pip install pillow`) for the montage
# (scripts/montage.py).
# Usage: scripts/pathtracer-figures.sh [OUT_DIR]   (default docs/src/figures)
set -euo pipefail
out=${1:-docs/src/figures}
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cargo build --release --example pathtracer --example bdpt --example smallpt
pt=target/release/examples/pathtracer

# render NAME ARGS...: renders to $tmp/NAME.png with $pt (the path tracer unless set
# otherwise) and records its label.
render() {
    local name=$1
    shift
    local line
    line=$("$pt" "$@" --out "$tmp/$name.png" | grep -m1 ' spp, ')
    # "<scene> W×H, N spp, <Strategy> strategy, <Sampler> sampler, T threads: S s, …"
    local spp strategy sampler
    spp=$(grep -oE "[0-9]+ spp" <<<"$line")
    strategy=$(grep -oE "[A-Za-z]+ strategy" <<<"$line" | cut -d' ' -f1 || true)
    sampler=$(grep -oE "[A-Za-z]+ sampler" <<<"$line" | cut -d' ' -f1)
    case $strategy in
        Bsdf) strategy="BSDF sampling" ;;
        Light) strategy="light sampling" ;;
        Mis) strategy="MIS" ;;
        "") strategy="BDPT" ;; # the bdpt example names no strategy
    esac
    echo "$strategy, ${sampler,,}, $spp" > "$tmp/$name.label"
}

for s in bsdf light mis; do render "cornell-$s" --scene cornell --width 256 --height 256 --spp 32 --strategy "$s"; done
for s in bsdf light mis; do render "veach-$s" --scene veach --width 384 --height 256 --spp 32 --strategy "$s"; done
# smallpt itself (the port: its own camera, tent filter and clamp) beside our MIS.
target/release/examples/smallpt --width 400 --height 300 --spp 64 --out "$tmp/smallpt-smallpt.png" >/dev/null
echo "smallpt (its port), 64 spp" > "$tmp/smallpt-smallpt.label"
render smallpt-mis --scene smallpt --width 400 --height 300 --spp 64 --strategy mis
# Chapter 1.5's bidirectional path tracing (the bdpt example, through the pathtracer's
# view of smallpt's scene) against MIS at about equal time (a BDPT sample costs about
# four times as much).
pt=target/release/examples/bdpt render smallpt-bdpt --scene smallpt --width 400 --height 300 --spp 16
# Bidirectional path tracing's four families of strategies on the Cornell box, each alone
# (`--only`): the weighted shares that add up to its picture.
for f in emission nee connection light-tracing; do
    pt=target/release/examples/bdpt render "cornell-$f" --scene cornell --width 256 --height 256 --spp 64 --only "$f"
done
echo "s = 0: the eye meets the light" > "$tmp/cornell-emission.label"
echo "s = 1: next-event estimation" > "$tmp/cornell-nee.label"
echo "s, t >= 2: connections" > "$tmp/cornell-connection.label"
echo "t = 1: light tracing" > "$tmp/cornell-light-tracing.label"
# Chapter 1.6's depth of field: the pinhole and a thin lens focused just in front of the
# glass sphere, same samples per pixel.
render cornell-pinhole --scene cornell --width 256 --height 256 --spp 256
echo "pinhole, 256 spp" > "$tmp/cornell-pinhole.label"
render cornell-lens --scene cornell --width 256 --height 256 --spp 256 --aperture 0.1 --focus-distance 3.3
echo "thin lens R = 0.1, focus 3.3, 256 spp" > "$tmp/cornell-lens.label"

# Chapter 1.5's sky: BSDF sampling alone and MIS with the environment light, same samples.
for s in bsdf mis; do render "sky-$s" --scene sky --width 384 --height 216 --spp 64 --strategy "$s"; done

m() { # OUT NAME...: the montage of the named renders with their labels
    local out=$1; shift
    local args=()
    for n in "$@"; do args+=("$tmp/$n.png" "$(cat "$tmp/$n.label")"); done
    # Labels of 13 px on a sheet ≤ 804 px wide, 20 px on Veach's 1160: ≥ 12 px at the
    # page's 750.
    local font=13 pngs=()
    for n in "$@"; do pngs+=("$tmp/$n.png"); done
    if python3 -c "import sys; from PIL import Image; sys.exit(sum(Image.open(a).width for a in sys.argv[1:]) <= 900)" "${pngs[@]}"; then font=20; fi
    python3 scripts/montage.py --font "$font" "$out" "${args[@]}"
}
m "$out/pathtracer_cornell.png" cornell-bsdf cornell-light cornell-mis
m "$out/pathtracer_veach.png" veach-bsdf veach-light veach-mis
m "$out/pathtracer_smallpt.png" smallpt-smallpt smallpt-mis
m "$out/pathtracer_dof.png" cornell-pinhole cornell-lens
m "$out/pathtracer_bdpt.png" smallpt-mis smallpt-bdpt
m "$out/pathtracer_sky.png" sky-bsdf sky-mis
m "$out/bdpt_strategies.png" cornell-emission cornell-nee cornell-connection cornell-light-tracing
echo "wrote $out/pathtracer_cornell.png, pathtracer_veach.png, pathtracer_smallpt.png, pathtracer_dof.png, pathtracer_bdpt.png, pathtracer_sky.png, bdpt_strategies.png"
