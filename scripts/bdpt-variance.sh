#!/usr/bin/env bash
# Where bidirectional path tracing's variance is: each family of strategies rendered alone
# (`bdpt --only`), and the whole, at two seeds; a render's variance per pixel is half the
# MSE between its two seeds (both unbiased), and the share of it in the worst 1 % of the
# pixels says how much is a few spots. The families' variances need not add up to the
# whole's: they are correlated (one sample's subpaths feed all four).
#
#   scripts/bdpt-variance.sh [DIR]   (default target/bdpt-variance; SIZE=WxH, 128x96 by
#   default, SPP=…, 64 by default)
set -euo pipefail
dir=${1:-target/bdpt-variance}
mkdir -p "$dir"
geometry=${SIZE:-128x96}
spp=${SPP:-64}
cargo build --release --example bdpt
bdpt=target/release/examples/bdpt
for scene in cornell smallpt; do
    for family in all emission nee connection light-tracing; do
        only=()
        [ "$family" = all ] || only=(--only "$family")
        for seed in 1 2; do
            "$bdpt" --scene "$scene" --width "${geometry%x*}" --height "${geometry#*x}" --spp "$spp" \
                --seed "$seed" "${only[@]}" --out "$dir/$scene-$family-$seed.pfm" >/dev/null
        done
    done
done
python3 - "$dir" <<'PY'
import struct, sys

def read(path):
    _, size, scale, data = open(path, 'rb').read().split(b'\n', 3)
    w, h = map(int, size.split())
    v = struct.unpack(('<' if float(scale) < 0 else '>') + 'f' * (3 * w * h), data[:12 * w * h])
    return [sum(v[3 * i:3 * i + 3]) / 3 for i in range(w * h)]

d = sys.argv[1]
for scene in ("cornell", "smallpt"):
    for family in ("all", "emission", "nee", "connection", "light-tracing"):
        a, b = read(f"{d}/{scene}-{family}-1.pfm"), read(f"{d}/{scene}-{family}-2.pfm")
        var = sorted(((x - y) ** 2 / 2 for x, y in zip(a, b)), reverse=True)
        total = sum(var)
        top = sum(var[:len(var) // 100]) / total if total > 0 else 0.0
        print(f"{scene:8} {family:14} variance per pixel {total / len(var):.3e}, {100 * top:4.1f} % of it in 1 % of the pixels")
PY
