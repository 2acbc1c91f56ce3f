#!/usr/bin/env bash
# Runs every statistical test binary under many seeds (PATHMATH_TEST_SEED) and counts the
# failures, to compare with what the tests' significance levels predict: a test that
# fails more often than α says is wrong (or tuned to its default seed), whatever its
# default run shows.
#
# Usage: [SWEEP_BINARIES="…"] scripts/seed-sweep.sh [FIRST [LAST]]   (default seeds 101..120: outside the
# default and outside 1..20). About 3 minutes per seed on 2 cores. Prints one line per
# binary and seed, then the totals; the failing tests' messages are kept in
# target/seed-sweep/<binary>-<seed>.log.
set -uo pipefail
first=${1:-101}
last=${2:-120}
dir=target/seed-sweep
mkdir -p "$dir"
cargo build --release --tests --examples >/dev/null 2>&1 || { echo "build failed"; exit 1; }
# SWEEP_BINARIES="a b …" limits the sweep to those binaries ("pathtracer" and "bdpt" for the
# examples); SWEEP_FILTER=… passes a test-name filter to each.
read -r -a binaries <<<"${SWEEP_BINARIES:-sampling sampling_glossy distributions environment octahedral harness properties sequence mis radiometry solid_angle light bsdf camera pathtracer bdpt}"
declare -A failed
for seed in $(seq "$first" "$last"); do
    for b in "${binaries[@]}"; do
        if [ "$b" = pathtracer ] || [ "$b" = bdpt ]; then
            args=(--example "$b")
        else
            args=(--test "$b")
        fi
        log="$dir/$b-$seed.log"
        if PATHMATH_TEST_SEED=$seed cargo test --release "${args[@]}" -- ${SWEEP_FILTER:-} >"$log" 2>&1; then
            echo "seed $seed $b: ok"
            rm -f "$log"
        else
            echo "seed $seed $b: FAILED ($(grep -cE '^test .* FAILED$' "$log") tests; see $log)"
            failed[$b]=$(( ${failed[$b]:-0} + 1 ))
        fi
    done
done
echo "== failures per binary over seeds $first..$last:"
for b in "${binaries[@]}"; do
    echo "$b: ${failed[$b]:-0}"
done
