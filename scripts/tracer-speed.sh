#!/usr/bin/env bash
# Throughput of two path tracer binaries side by side: camera samples per second on one
# thread, runs alternating between the binaries so that the machine's drift hits both
# alike; prints every run, then each binary's median and the ratio of the medians.
#
# Usage: scripts/tracer-speed.sh OLD NEW [RUNS]   (default 9 runs each), with OLD and NEW
# path tracer binaries that take --scene/--width/--height/--spp/--threads/--out, e.g. one
# built from an older commit in a worktree:
#   git worktree add /tmp/old <commit> && (cd /tmp/old && cargo build --release --example pathtracer)
#   scripts/tracer-speed.sh /tmp/old/target/release/examples/pathtracer target/release/examples/pathtracer
# Scenes: the Cornell box at 192² and smallpt's at 256 × 192, 32 samples per pixel (MIS,
# Sobol: the defaults). Nothing else should run meanwhile.
set -euo pipefail
old=$1
new=$2
runs=${3:-9}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for spec in "cornell 192 192" "smallpt 256 192"; do
    set -- $spec
    a=()
    b=()
    for _ in $(seq "$runs"); do
        for which in old new; do
            bin=$([ "$which" = old ] && echo "$old" || echo "$new")
            r=$("$bin" --scene "$1" --width "$2" --height "$3" --spp 32 --threads 1 --out "$out/x.png" | grep -oE "[0-9.]+ M samples/s" | head -1 | cut -d' ' -f1)
            if [ "$which" = old ]; then a+=("$r"); else b+=("$r"); fi
        done
    done
    python3 - "$1" "${a[*]}" "${b[*]}" <<'PY'
import statistics, sys
scene, a, b = sys.argv[1], list(map(float, sys.argv[2].split())), list(map(float, sys.argv[3].split()))
print(f"{scene}: old {a}\n{scene}: new {b}")
print(f"{scene}: median old {statistics.median(a):.3f}, new {statistics.median(b):.3f} M samples/s: new/old = {statistics.median(b) / statistics.median(a):.3f}")
PY
done
