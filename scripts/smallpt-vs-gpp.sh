#!/usr/bin/env bash
# The path tracer's efficiency against g++'s smallpt itself, both run side by side on
# THREADS threads (default 1) at 256 × 192 and 64 samples per pixel, scored as a reader
# sees them: the RMSE of each program's 8-bit image (smallpt's tone map: clamp to
# [0, 1], gamma 2.2, +0.5 and truncate) against a long render by *another* estimator,
# tone-mapped the same way but not rounded. g++'s smallpt is scored against BSDF
# sampling's reference, ours (MIS, Sobol) against bidirectional path tracing's, and
# bidirectional path tracing (Sobol, 64 spp too, timed in the same alternation) against
# BSDF sampling's; efficiency is 1/(MSE · seconds).
#
# Usage: scripts/smallpt-vs-gpp.sh SMALLPT [DIR] [RUNS]
#   SMALLPT  a smallpt binary built with g++ -O3 -fopenmp (its own make line; add
#            -march=native to build it for the machine, as this repository's builds
#            are: .cargo/config.toml) from smallpt's published source (it is not in this
#            repository), taking `spp width height` as its arguments;
#            OMP_NUM_THREADS=THREADS sets its threads
#   DIR      where the references are (scripts/smallpt-efficiency.sh makes them;
#            default target/smallpt-efficiency); rendered here if missing (~20 minutes)
#   RUNS     alternating timed runs of each program (default 5; medians)
#   REF_SPP  (environment) the references' samples per pixel (default 16384; their noise
#            adds the same to both programs' MSE, so a smaller one understates the ratio)
#   THREADS  (environment) threads of each program (default 1: smallpt's loop is OpenMP's
#            and ours rayon's, so at 2 both use the 2 cores)
#   REF_OURS (environment) the reference ours is scored against, if not DIR/ref-bdpt-a.pfm
#            (any long render of the scene by an estimator other than MIS: smallpt's
#            estimator's, say, from an earlier sitting)
# Nothing else should run meanwhile: the times are the measurement.
set -euo pipefail
smallpt=$(realpath "$1")
dir=${2:-target/smallpt-efficiency}
runs=${3:-5}
ref_spp=${REF_SPP:-16384}
threads=${THREADS:-1}
mkdir -p "$dir"
cargo build --release --example pathtracer --example bdpt
cp target/release/examples/pathtracer "$dir/pathtracer"
cp target/release/examples/bdpt "$dir/bdpt"
size=(--width 256 --height 192)
ref_ours=${REF_OURS:-$dir/ref-bdpt-a.pfm}
[ -f "$ref_ours" ] || "$dir/bdpt" --scene smallpt "${size[@]}" --sampler independent --spp "$ref_spp" --seed 201 --out "$ref_ours"
[ -f "$dir/ref-bsdf.pfm" ] || "$dir/pathtracer" --scene smallpt "${size[@]}" --strategy bsdf --sampler independent --spp "$ref_spp" --seed 203 --out "$dir/ref-bsdf.pfm"

now() { date +%s.%N; }
gpp=()
ours=()
bdpt=()
for run in $(seq "$runs"); do
    t0=$(now)
    (cd "$dir" && OMP_NUM_THREADS=$threads "$smallpt" 64 256 192 >/dev/null 2>&1)
    t1=$(now)
    gpp+=("$(python3 -c "print($t1 - $t0)")")
    out=$("$dir/pathtracer" --scene smallpt "${size[@]}" --spp 64 --threads "$threads" --seed "$run" --out "$dir/ours-64.pfm")
    ours+=("$(grep -oE 'threads: [0-9.]+ s' <<<"$out" | grep -oE '[0-9.]+')")
    out=$("$dir/bdpt" --scene smallpt "${size[@]}" --spp 64 --threads "$threads" --seed "$run" --out "$dir/bdpt-64.pfm")
    bdpt+=("$(grep -oE 'threads: [0-9.]+ s' <<<"$out" | grep -oE '[0-9.]+')")
done

python3 - "$dir" "${gpp[*]}" "${ours[*]}" "$ref_ours" "${bdpt[*]}" <<'PY'
import statistics, struct, sys

d, gpp_t, ours_t = sys.argv[1], list(map(float, sys.argv[2].split())), list(map(float, sys.argv[3].split()))
bdpt_t = list(map(float, sys.argv[5].split()))

def pfm(path):
    """Rows top to bottom, as a list of (r, g, b) per pixel (PFM stores them bottom up)."""
    header, size, scale, data = open(path, 'rb').read().split(b'\n', 3)
    w, h = map(int, size.split())
    v = struct.unpack(('<' if float(scale) < 0 else '>') + 'f' * (3 * w * h), data[:12 * w * h])
    rows = [[v[3 * (y * w + x):3 * (y * w + x) + 3] for x in range(w)] for y in range(h)]
    return (w, h), [p for row in reversed(rows) for p in row]

def ppm(path):
    t = open(path).read().split()
    assert t[0] == 'P3'
    w, h = int(t[1]), int(t[2])
    v = list(map(int, t[4:4 + 3 * w * h]))
    return (w, h), [tuple(v[3 * i:3 * i + 3]) for i in range(w * h)]

tone = lambda x: max(0.0, min(1.0, x)) ** (1 / 2.2) * 255 + 0.5  # smallpt's toInt, unrounded
def mse(a, b):
    return sum((x - y) ** 2 for p, q in zip(a, b) for x, y in zip(p, q)) / (3 * len(a))

(ws, ref_s), (wb, ref_b) = pfm(sys.argv[4]), pfm(f'{d}/ref-bsdf.pfm')
(wg, gpp), (wo, ours) = ppm(f'{d}/image.ppm'), pfm(f'{d}/ours-64.pfm')
assert ws == wb == wg == wo, (ws, wb, wg, wo)
tm = lambda img: [tuple(tone(c) for c in p) for p in img]
ref_s, ref_b = tm(ref_s), tm(ref_b)
ours8 = [tuple(int(c) for c in p) for p in tm(ours)]
m_gpp, m_ours = mse(gpp, ref_b), mse(ours8, ref_s)
tg, to = statistics.median(gpp_t), statistics.median(ours_t)
print(f"g++ smallpt, 64 spp: {tg:.2f} s (median of {gpp_t}), 8-bit RMSE {m_gpp ** 0.5:.3f} against BSDF sampling's reference: efficiency {1 / (m_gpp * tg):.4g}")
print(f"ours, MIS + Sobol, 64 spp: {to:.2f} s (median of {ours_t}), 8-bit RMSE {m_ours ** 0.5:.3f} against {sys.argv[4]}: efficiency {1 / (m_ours * to):.4g}")
print(f"the two references differ by an 8-bit RMSE of {mse(ref_s, ref_b) ** 0.5:.3f} (their noise and any difference of the scenes)")
print(f"ours / g++ smallpt: {(1 / (m_ours * to)) / (1 / (m_gpp * tg)):.2f}x the efficiency")
_, bd = pfm(f'{d}/bdpt-64.pfm')
m_bd, tb = mse([tuple(int(c) for c in p) for p in tm(bd)], ref_b), statistics.median(bdpt_t)
print(f"ours, BDPT + Sobol, 64 spp: {tb:.2f} s (median of {bdpt_t}), 8-bit RMSE {m_bd ** 0.5:.3f} against BSDF sampling's reference: efficiency {1 / (m_bd * tb):.4g}, {(1 / (m_bd * tb)) / (1 / (m_gpp * tg)):.2f}x g++ smallpt's")
PY
