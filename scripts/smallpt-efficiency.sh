#!/usr/bin/env bash
# Efficiency 1/(MSE · CPU-seconds) on smallpt's scene of smallpt's own estimator
# (`--strategy smallpt`) and of the path tracer's, against reference renders: the
# measurement behind chapter 1.5's comparison with smallpt. About 25 minutes on 2 cores.
# Usage: scripts/smallpt-efficiency.sh [DIR]   (default target/smallpt-efficiency)
#
# Two image spaces: `linear` (the unclamped mean radiance, --no-clamp) and `clamped`
# (smallpt's image formation: each subpixel's mean clamped to [0, 1]). Per space, a
# reference of 16384 spp (MIS, Sobol) and a check render of 4096 spp with another seed:
# the check's MSE against the reference is the sum of both renders' own MSEs, so at
# least 5× the reference's (MSE falls at least as 1/N) — an upper bound on how much of
# each measured MSE is the reference's. Images are 256 × 192; every measured render
# runs on one thread, so CPU-seconds = seconds.
set -euo pipefail
dir=${1:-target/smallpt-efficiency}
mkdir -p "$dir"
cargo build --release --example pathtracer
pt=target/release/examples/pathtracer
size=(--scene smallpt --width 256 --height 192)
for space in linear clamped; do
    clamp=(); [ "$space" = linear ] && clamp=(--no-clamp)
    ref="$dir/ref-$space.pfm"
    [ -f "$ref" ] || "$pt" "${size[@]}" "${clamp[@]}" --spp 16384 --seed 201 --out "$ref"
    echo "== $space: reference check (4096 spp, another seed)"
    "$pt" "${size[@]}" "${clamp[@]}" --spp 4096 --seed 202 --out "$dir/check-$space.pfm" --reference "$ref" | grep MSE
    for config in "smallpt independent" "bsdf independent" "mis independent" "light sobol" "mis sobol"; do
        set -- $config
        for spp in 16 64 256; do
            echo "== $space: --strategy $1 --sampler $2 --spp $spp"
            "$pt" "${size[@]}" "${clamp[@]}" --strategy "$1" --sampler "$2" --spp "$spp" --seed 7 --threads 1 \
                --out "$dir/$space-$1-$2-$spp.pfm" --reference "$ref" | grep -E "samples/s|MSE"
        done
    done
done
