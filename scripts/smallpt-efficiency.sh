#!/usr/bin/env bash
# Efficiency 1/(MSE · CPU-seconds) on smallpt's scene through the path tracer's view of it
# (a pinhole with smallpt's field of view and near clip), 256 × 192, linear radiance, of
# the path tracer's estimators and of bidirectional path tracing (the bdpt example), each
# against a reference that a *different* estimator rendered: BSDF sampling, light
# sampling and MIS against a long render by bidirectional path tracing, and bidirectional
# path tracing against a long render of BSDF sampling. (A reference made by the
# estimator under test shares its bias, and the MSE then leaves the bias out.) The
# measurement behind chapter 1.5's comparisons.
#
# A reference's own error adds to every MSE measured against it (independent errors
# add). Two bidirectional references with different seeds differ by twice that error: it
# is printed and subtracted from the MSEs measured against the first. The BSDF
# reference's own MSE is BSDF sampling's at 256 spp (less the bidirectional reference's)
# times 256 / REF_SPP — an unbiased estimator's MSE falls as 1/N — and is subtracted
# from bidirectional path tracing's: BSDF sampling's variance per sample is ~10× BDPT's,
# so at REF_SPP = 32 × 256 it is as large as what it is compared with.
#
# Usage: scripts/smallpt-efficiency.sh [DIR]   (default target/smallpt-efficiency;
# REF_SPP=… sets the references' samples per pixel, 16384 by default; SIZE=WxH the image
# size, 256x192 by default). About 40 minutes on 2 cores at the defaults: the references
# use both, the measured renders one thread (so CPU-seconds are seconds). Nothing else
# should run meanwhile: the timings are the measurement. The references are kept in DIR
# and reused by later runs (of the same size and REF_SPP: keep a DIR per size).
set -euo pipefail
dir=${1:-target/smallpt-efficiency}
mkdir -p "$dir"
cargo build --release --example pathtracer --example bdpt
# Copies, so that a rebuild during the run cannot change the programs being measured.
cp target/release/examples/pathtracer "$dir/pathtracer"
cp target/release/examples/bdpt "$dir/bdpt"
pt="$dir/pathtracer"
geometry=${SIZE:-256x192}
size=(--width "${geometry%x*}" --height "${geometry#*x}")
ref_spp=${REF_SPP:-16384}
[ -f "$dir/ref-bdpt-a.pfm" ] || "$dir/bdpt" --scene smallpt "${size[@]}" --sampler independent --spp "$ref_spp" --seed 201 --out "$dir/ref-bdpt-a.pfm"
[ -f "$dir/ref-bdpt-b.pfm" ] || "$dir/bdpt" --scene smallpt "${size[@]}" --sampler independent --spp "$ref_spp" --seed 202 --out "$dir/ref-bdpt-b.pfm"
[ -f "$dir/ref-bsdf.pfm" ] || "$pt" --scene smallpt "${size[@]}" --strategy bsdf --sampler independent --spp "$ref_spp" --seed 203 --out "$dir/ref-bsdf.pfm"

# Each bidirectional reference's own MSE: half the MSE between the two.
ref_mse=$(python3 -c "print($(python3 scripts/mse.py "$dir/ref-bdpt-a.pfm" "$dir/ref-bdpt-b.pfm") / 2)")
echo "== each bidirectional reference's own MSE: $ref_mse (half the MSE between the two); subtracted below"

for config in "bsdf independent" "mis independent" "light sobol" "mis sobol" "bdpt independent" "bdpt sobol"; do
    set -- $config
    ref="$dir/ref-bdpt-a.pfm"
    sub=$ref_mse
    prog=("$pt" --scene smallpt --strategy "$1")
    if [ "$1" = bdpt ]; then ref="$dir/ref-bsdf.pfm"; sub=$bsdf_ref_mse; prog=("$dir/bdpt" --scene smallpt); fi
    for spp in 16 64 256; do
        out=$("${prog[@]}" "${size[@]}" --sampler "$2" --spp "$spp" --seed 7 --threads 1 \
            --out "$dir/$1-$2-$spp.pfm")
        rate=$(grep -oE "[0-9.]+ M samples/s" <<<"$out" | head -1)
        mse=$(python3 scripts/mse.py "$dir/$1-$2-$spp.pfm" "$ref")
        # One thread: CPU-seconds are the render's seconds.
        cpu=$(grep -oE "threads: [0-9.]+ s" <<<"$out" | grep -oE "[0-9.]+")
        python3 -c "
m, r, c = $mse, $sub, $cpu
print(f'$1 ($2) {$spp:>3} spp: $rate, MSE {m:.4e}, less the reference\'s {m - r:.4e}, {c:.2f} CPU-s: efficiency {1 / ((m - r) * c):.4g}')"
        if [ "$1 $spp" = "bsdf 256" ]; then
            bsdf_ref_mse=$(python3 -c "print(($mse - $ref_mse) * 256 / $ref_spp)")
            echo "== the BSDF reference's own MSE: $bsdf_ref_mse (BSDF sampling's at 256 spp × 256 / $ref_spp); subtracted from BDPT's"
        fi
    done
done
