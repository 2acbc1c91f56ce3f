#!/usr/bin/env bash
# The path tracer (and bidirectional path tracing) against Mitsuba 3 on the same Cornell
# box (scripts/mitsuba_cornell.py documents the matched settings): throughput, and
# efficiency 1/(MSE · seconds) against long references of both programs, for each of
# Mitsuba's samplers (independent, stratified, multijitter, ldsampler), so that ours is
# compared with Mitsuba at its best on the scene. Not run by .ci/run (it installs Mitsuba
# from PyPI and takes about 15 minutes at SEEDS=3); the book's appendix has its last run.
#
#   scripts/mitsuba-compare.sh [DIR]    (default target/mitsuba-compare)
#
# Needs: python3 with venv and pip (Mitsuba 3.9.1 and numpy go into DIR/venv), and
# Debian's libllvm19 for Mitsuba's LLVM backend (installed with apt-get when missing
# and run as root; LLVM 15, the system's, fails to compile its kernels: "Cannot select
# fminimum"). REF_SPP (default 65536) sets the references' samples per pixel, SEEDS
# (default 4) the number of measured renders per configuration, BASELINE=1 adds ours
# built for the x86-64 baseline beside ours built for this machine (the repository's
# builds are, as Mitsuba's kernels are: .cargo/config.toml).
#
# What is timed: each renderer's whole process (`date` around it: start-up, Mitsuba's
# scene load and JIT compilation included), and each one's own report of its render
# (ours: the render loop; Mitsuba: `mi.render` after a 1-spp warm-up that compiled the
# kernels). Both use the 2 cores. Nothing else should run meanwhile.
set -euo pipefail
dir=${1:-target/mitsuba-compare}
mkdir -p "$dir"
ref_spp=${REF_SPP:-65536}
seeds=${SEEDS:-4}

llvm=/usr/lib/x86_64-linux-gnu/libLLVM-19.so
if [ ! -e "$llvm" ]; then
    if [ "$(id -u)" = 0 ]; then apt-get install -y libllvm19 >/dev/null; else echo "install Debian's libllvm19 first" >&2; exit 1; fi
fi
export DRJIT_LIBLLVM_PATH=$llvm
if [ ! -x "$dir/venv/bin/python" ]; then
    python3 -m venv "$dir/venv"
    "$dir/venv/bin/pip" install -q mitsuba==3.9.1 drjit==1.5.0 numpy
fi
py="$dir/venv/bin/python"
mts=(scripts/mitsuba_cornell.py)

cargo build --release --example pathtracer --example bdpt
# Copies: a rebuild cannot change what is measured.
cp target/release/examples/pathtracer "$dir/pathtracer"
cp target/release/examples/bdpt "$dir/bdpt"
# BASELINE=1 also measures ours built for the x86-64 baseline instead of this machine
# (RUSTFLAGS="" replaces .cargo/config.toml's target-cpu=native), in the same run.
configs=("ours independent" "ours sobol" "bdpt sobol")
if [ "${BASELINE:-0}" = 1 ]; then
    RUSTFLAGS="" cargo build --release --target-dir target/baseline --example pathtracer --example bdpt
    cp target/baseline/release/examples/pathtracer "$dir/pathtracer-baseline"
    cp target/baseline/release/examples/bdpt "$dir/bdpt-baseline"
    configs+=("ours-baseline sobol" "bdpt-baseline sobol")
fi
pt="$dir/pathtracer"

now() { date +%s.%N; }
# whole-process seconds of a command, its stdout kept in $dir/last.txt
timed() { local t0 t1; t0=$(now); "$@" >"$dir/last.txt" 2>&1; t1=$(now); python3 -c "print(f'{$t1 - $t0:.2f}')"; }

echo "== throughput: 256² × 256 spp, 2 threads (whole process, and the renderer's own timer)"
for run in 1 2; do
    for s in independent sobol; do
        w=$(timed "$pt" --width 256 --height 256 --spp 256 --sampler "$s" --seed 1 --out "$dir/tp-ours-$s.pfm")
        echo "ours ($s), run $run: process ${w} s; $(grep -oE '[0-9.]+ s, [0-9.]+ M samples/s' "$dir/last.txt")"
    done
    w=$(timed "$py" "${mts[@]}" --width 256 --height 256 --spp 256 --seed 1 --out "$dir/tp-mitsuba.pfm")
    echo "mitsuba (independent), run $run: process ${w} s; $(grep -oE '[0-9.]+ s, [0-9.]+ M samples/s' "$dir/last.txt")"
done

echo "== references: 64² × $ref_spp spp"
[ -f "$dir/ref-ours.pfm" ] || "$pt" --width 64 --height 64 --spp "$ref_spp" --sampler independent --seed 999 --out "$dir/ref-ours.pfm" | tail -1
[ -f "$dir/ref-mitsuba.pfm" ] || "$py" "${mts[@]}" --width 64 --height 64 --spp 1024 --passes $((ref_spp / 1024)) --seed 5000 --out "$dir/ref-mitsuba.pfm"

mse() {
    "$py" - "$@" <<'PY'
import sys
import numpy as np
def read(p):
    parts = open(p, 'rb').read().split(b'\n', 3)
    w, h = map(int, parts[1].split())
    return np.frombuffer(parts[3][:12 * w * h], dtype='<f4' if float(parts[2]) < 0 else '>f4').astype(np.float64)
a, b = read(sys.argv[1]), read(sys.argv[2])
print(f"{np.mean((a - b) ** 2):.4e}")
PY
}
between=$(mse "$dir/ref-ours.pfm" "$dir/ref-mitsuba.pfm")
echo "MSE between the two references: $between (each one's own noise, plus any difference of the scenes squared)"

echo "== efficiency: 64² × 1024 spp, $seeds seeds, MSE against both references"
rm -f "$dir/efficiency.txt"
for config in "${configs[@]}" "mitsuba independent" "mitsuba stratified" "mitsuba multijitter" "mitsuba ldsampler"; do
    set -- $config
    for seed in $(seq 1 "$seeds"); do
        out="$dir/eff-$1-$2-$seed.pfm"
        if [ "$1" = ours ]; then
            w=$(timed "$pt" --width 64 --height 64 --spp 1024 --sampler "$2" --seed "$seed" --out "$out")
        elif [ "$1" = ours-baseline ]; then
            w=$(timed "$dir/pathtracer-baseline" --width 64 --height 64 --spp 1024 --sampler "$2" --seed "$seed" --out "$out")
        elif [ "$1" = bdpt-baseline ]; then
            w=$(timed "$dir/bdpt-baseline" --width 64 --height 64 --spp 1024 --sampler "$2" --seed "$seed" --out "$out")
        elif [ "$1" = bdpt ]; then
            w=$(timed "$dir/bdpt" --width 64 --height 64 --spp 1024 --sampler "$2" --seed "$seed" --out "$out")
        else
            w=$(timed "$py" "${mts[@]}" --width 64 --height 64 --spp 1024 --sampler "$2" --seed "$seed" --out "$out")
        fi
        r=$(grep -oE '[0-9.]+ s, [0-9.]+ M samples/s' "$dir/last.txt" | grep -oE '^[0-9.]+')
        a=$(mse "$out" "$dir/ref-ours.pfm"); b=$(mse "$out" "$dir/ref-mitsuba.pfm")
        python3 -c "print(f'$1 ($2) seed $seed: render {$r:.2f} s, process {$w:.2f} s; MSE vs ours {$a:.3e}, vs Mitsuba {$b:.3e}; efficiency 1/(MSE_Mitsuba-ref · render s) {1 / ($b * $r):.4g}, · process s {1 / ($b * $w):.4g}')" | tee -a "$dir/efficiency.txt"
    done
done

echo "== medians over the seeds (efficiency by render calls, by whole processes)"
python3 - "$dir/efficiency.txt" <<'PY'
import re, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    m = re.match(r"(\S+ \(\S+\)) seed \d+: .*vs Mitsuba ([0-9.e+-]+); .*render s\) ([0-9.e+-]+), · process s ([0-9.e+-]+)", line)
    if m:
        rows.setdefault(m.group(1), []).append(tuple(float(x) for x in m.group(2, 3, 4)))
best = max((statistics.median(r[1] for r in v), k) for k, v in rows.items() if k.startswith("mitsuba"))
for k, v in rows.items():
    mse, eff, proc = (statistics.median(r[i] for r in v) for i in range(3))
    print(f"{k:24} MSE {mse:.3e}  efficiency {eff:7.1f} (render), {proc:7.1f} (process); {eff / best[0]:.2f}x {best[1]}'s (render)")
PY
