#!/usr/bin/env bash
# The README's first picture, the Cornell box at 512², as a newcomer sees it: the path
# tracer at its defaults (MIS, 64 samples per pixel) against bidirectional path tracing
# at SPP samples per pixel (default 20: about the same time on two threads), each
# against a long render by the *other* estimator (a reference by the estimator under
# test shares its bias). Printed per render: seconds, MSE, and the "specks": pixels
# whose tone-mapped value (clamped to [0, 1], sRGB) is above the reference's by more
# than 0.2 in some channel, a speck brighter than its surroundings by a fifth of white,
# what the eye picks out as a firefly (a reference's own noise at its samples per pixel
# makes few of them: its count against the other reference is printed too).
#
#   scripts/default-picture.sh [DIR]   (default target/default-picture; SPP=…, seeds 1
#   and 2; about 8 minutes on two cores, most of it the references)
set -euo pipefail
dir=${1:-target/default-picture}
spp=${SPP:-20}
mkdir -p "$dir"
cargo build --release --example pathtracer --example bdpt
pt=target/release/examples/pathtracer
bd=target/release/examples/bdpt
[ -f "$dir/ref-pt.pfm" ] || "$pt" --spp 1024 --seed 78 --out "$dir/ref-pt.pfm" >/dev/null
[ -f "$dir/ref-bdpt.pfm" ] || "$bd" --spp 256 --seed 77 --out "$dir/ref-bdpt.pfm" >/dev/null
for seed in 1 2; do
    echo "pathtracer, 64 spp, seed $seed: $("$pt" --seed "$seed" --out "$dir/pt-$seed.pfm" | grep -oE '[0-9.]+ s,')"
    echo "bdpt, $spp spp, seed $seed: $("$bd" --spp "$spp" --seed "$seed" --out "$dir/bdpt-$seed.pfm" | grep -oE '[0-9.]+ s,')"
done
python3 - "$dir" <<'PY'
import struct, sys

def read(path):
    _, size, scale, data = open(path, 'rb').read().split(b'\n', 3)
    w, h = map(int, size.split())
    return struct.unpack(('<' if float(scale) < 0 else '>') + 'f' * (3 * w * h), data[:12 * w * h])

def srgb(x):
    x = min(max(x, 0.0), 1.0)
    return 12.92 * x if x <= 0.0031308 else 1.055 * x ** (1 / 2.4) - 0.055

def score(image, ref):
    mse = sum((a - b) ** 2 for a, b in zip(image, ref)) / len(ref)
    t, r = [srgb(a) for a in image], [srgb(b) for b in ref]
    specks = sum(1 for i in range(0, len(t), 3) if max(t[i + c] - r[i + c] for c in range(3)) > 0.2)
    return mse, specks

d = sys.argv[1]
ref_pt, ref_bd = read(f"{d}/ref-pt.pfm"), read(f"{d}/ref-bdpt.pfm")
print("the references against each other: MSE {:.3e}, specks {} (the path tracer's against BDPT's)".format(*score(ref_pt, ref_bd)))
for name, ref, against in (("pt", ref_bd, "BDPT's"), ("bdpt", ref_pt, "the path tracer's")):
    for seed in (1, 2):
        mse, specks = score(read(f"{d}/{name}-{seed}.pfm"), ref)
        print(f"{name} seed {seed}: against {against} reference, MSE {mse:.3e}, specks {specks}")
PY
