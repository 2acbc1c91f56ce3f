#!/usr/bin/env bash
# Efficiency 1/(MSE · CPU-seconds) of the path tracer on smallpt's scene, per strategy and
# sampler, against a reference render — the measurement behind chapter 1.5's comparison
# with smallpt. About 10 minutes on 2 cores. Usage: scripts/smallpt-efficiency.sh [DIR]
#
# The reference is two 4096-spp MIS/Sobol renders with different seeds; the second prints
# its MSE against the first, which is twice one reference's own MSE (independent errors
# add): subtract half of it from each measured MSE for the error against the truth.
# Images are 256 × 192 and linear (.pfm: smallpt's subpixel clamp is not applied), every
# measured render runs on one thread so that CPU-seconds = seconds.
set -euo pipefail
dir=${1:-target/smallpt-efficiency}
mkdir -p "$dir"
cargo build --release --example pathtracer
pt=target/release/examples/pathtracer
size=(--scene smallpt --width 256 --height 192)
[ -f "$dir/ref1.pfm" ] || "$pt" "${size[@]}" --spp 4096 --seed 101 --out "$dir/ref1.pfm"
"$pt" "${size[@]}" --spp 4096 --seed 102 --out "$dir/ref2.pfm" --reference "$dir/ref1.pfm" | grep MSE
for config in "bsdf independent" "bsdf sobol" "light sobol" "mis independent" "mis sobol"; do
    set -- $config
    for spp in 16 64 256; do
        echo "== --strategy $1 --sampler $2 --spp $spp"
        "$pt" "${size[@]}" --strategy "$1" --sampler "$2" --spp "$spp" --seed 7 --threads 1 \
            --out "$dir/$1-$2-$spp.pfm" --reference "$dir/ref1.pfm" | grep -E "samples/s|MSE"
    done
done
