#!/usr/bin/env bash
# Chapter 1.5's path tracer built in stages, each stage one command line of the same
# program: direct light by BSDF sampling, by light sampling, by MIS; then indirect light,
# without and with Russian roulette; then QMC (Sobol) instead of independent samples.
# Each stage renders the Cornell box at 128² × 64 spp on 2 threads and is scored by its MSE
# against a long render by *another* estimator (light sampling, or BSDF sampling for the
# light-sampling stage), and by its efficiency 1/(MSE · CPU-seconds): the inverse of the
# MSE it reaches in one CPU-second, i.e. the MSE at equal time. The references' own MSE
# adds to every figure: they have 64× (light sampling, 4096 spp) and 256× (BSDF sampling,
# 16 384 spp) the stages' samples, so it is about 1/64 of the MSE of a stage with the
# reference's own variance (1.5 %), and less for the noisier stages.
#
# Writes docs/src/figures/pathtracer_stages.png (the six stages, labelled) and prints the
# table for the chapter. Needs Python 3 with Pillow (scripts/montage.py). ~6 minutes.
# Usage: scripts/pathtracer-stages.sh [OUT_DIR]   (default docs/src/figures)
set -euo pipefail
out=${1:-docs/src/figures}
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cargo build --release --example pathtracer
pt=target/release/examples/pathtracer
common=(--scene cornell --width 128 --height 128 --threads 2)

echo "references (long renders by other estimators) ..."
"$pt" "${common[@]}" --strategy light --sampler independent --max-depth 1 --spp 4096 --seed 9001 --out "$tmp/direct-light.pfm" | head -1
"$pt" "${common[@]}" --strategy bsdf --sampler independent --max-depth 1 --spp 16384 --seed 9002 --out "$tmp/direct-bsdf.pfm" | head -1
"$pt" "${common[@]}" --strategy light --sampler independent --spp 4096 --seed 9003 --out "$tmp/full-light.pfm" | head -1

# stage NAME LABEL REFERENCE ARGS...
stage() {
    local name=$1 label=$2 ref=$3
    shift 3
    # Three runs of the same (deterministic) render: the MSE is the same each time, and
    # the median time tames the noise of sub-second runs on a shared machine.
    local log times=()
    # The first two write the picture, the third the linear image the MSE is taken of.
    for ext in png png pfm; do
        log=$("$pt" "${common[@]}" --spp 64 --seed 1 --out "$tmp/$name.$ext" "$@")
        times+=("$(grep -oE 'threads: [0-9.]+ s' <<<"$log" | grep -oE '[0-9.]+ s' | cut -d' ' -f1)")
    done
    local secs mse
    secs=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 2p)
    mse=$(python3 scripts/mse.py "$tmp/$name.pfm" "$tmp/$ref.pfm")
    # Efficiency 1/(MSE · CPU-seconds), CPU-seconds = wall seconds × 2 threads.
    printf '| %s | `%s` | %s | %.3g | %.3g |\n' "$label" "$*" "$secs" "$mse" "$(awk -v m="$mse" -v s="$secs" 'BEGIN { print 1 / (m * s * 2) }')" | tee -a "$tmp/table"
    echo "$label" > "$tmp/$name.label"
}
echo "| stage | flags (with --scene cornell --width 128 --height 128 --spp 64) | seconds | MSE | efficiency |" > "$tmp/table"
echo "|---|---|---|---|---|" >> "$tmp/table"
stage s1 "1 BSDF, direct" direct-light --strategy bsdf --sampler independent --max-depth 1
stage s2 "2 light, direct" direct-bsdf --strategy light --sampler independent --max-depth 1
stage s3 "3 MIS, direct" direct-light --strategy mis --sampler independent --max-depth 1
stage s4 "4 + indirect" full-light --strategy mis --sampler independent --no-roulette
stage s5 "5 + roulette" full-light --strategy mis --sampler independent
stage s6 "6 + Sobol" full-light --strategy mis --sampler sobol

args=()
for n in s1 s2 s3 s4 s5 s6; do args+=("$tmp/$n.png" "$(cat "$tmp/$n.label")"); done
# Three by two, each 128² render doubled: 776 px wide, shown at 750.
python3 scripts/montage.py --columns 3 --scale 2 "$out/pathtracer_stages.png" "${args[@]}"
echo
cat "$tmp/table"
echo "wrote $out/pathtracer_stages.png"
