#!/usr/bin/env bash
# bench_threads.sh - how a frame scales with threads, and what the machine
# allows: bench on one thread, bench --threads T, and T one-thread bench
# processes at once, each pinned to a processor of its own ("copies").
#
#   examples/bench_threads.sh [bench options...]     (default: the scenes below)
#
# The copies share nothing but the machine (caches, memory, the cores'
# clocks, a virtual machine's host), so T / (their median frame time / one
# alone) is the most T threads could gain on this machine for this scene:
# the "ceiling" column. On a machine whose processors are really free and
# alike it is close to T; on a shared virtual machine it can be far below.
#
# Environment:
#   BENCH    the benchmark (default: build/bench of this repository)
#   T        threads (default 2)
#   RUNS     interleaved rounds (default 3); each round runs one thread,
#            T threads and the copies; the table gives medians over rounds
#   FRAMES   timed frames a run (default 40)
#   SCENES   ';'-separated bench option sets (default: the issue's scenes)
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BENCH="${BENCH:-$REPO/build/bench}"
T="${T:-2}"
RUNS="${RUNS:-3}"
FRAMES="${FRAMES:-40}"
DEFAULT_SCENES="--mode flat;--mode gouraud;--mode phong;--mode phong --spot --point"
DEFAULT_SCENES+=";--seg 256 --mode flat;--seg 256 --mode phong"
DEFAULT_SCENES+=";--seg 1024 --mode gouraud;--seg 1024 --mode phong"
DEFAULT_SCENES+=";--w 256 --h 256 --mode flat;--w 256 --h 256 --mode gouraud"
DEFAULT_SCENES+=";--w 256 --h 256 --mode phong"
DEFAULT_SCENES+=";--mode phong --samples 4;--mode phong --objects 16"
if [ "$#" -gt 0 ]; then SCENES="$*"; fi
SCENES="${SCENES:-$DEFAULT_SCENES}"

if [ ! -x "$BENCH" ]; then
    printf 'bench_threads: %s not found; build it first (cmake --build build --target bench)\n' \
        "$BENCH" >&2
    exit 1
fi
CPUS="$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)"
if [ "$CPUS" -lt "$T" ]; then
    printf 'bench_threads: %s processors online, fewer than T=%s\n' "$CPUS" "$T" >&2
    exit 1
fi

ms_of() { sed -n 's/^RESULT .* ms_med=\([0-9.]*\) .*/\1/p'; }

# One scene's frames: the bench options, then the frame count for its size.
frames_for() {
    case "$1" in
    *"--seg 1024"*) echo $((FRAMES / 4 > 5 ? FRAMES / 4 : 5)) ;;
    *"--objects"* | *"--samples"*) echo $((FRAMES / 2 > 5 ? FRAMES / 2 : 5)) ;;
    *"--w 256"*) echo $((FRAMES * 5)) ;;
    *) echo "$FRAMES" ;;
    esac
}

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

printf '| scene | 1 thread ms | %s threads ms | speed-up | %s copies ms | ceiling |\n' "$T" "$T"
printf '|---|---|---|---|---|---|\n'
IFS=';' read -r -a LIST <<<"$SCENES"
for sc in "${LIST[@]}"; do
    # shellcheck disable=SC2206
    opts=($sc)
    f="$(frames_for "$sc")"
    one=() many=() copies=()
    for ((r = 0; r < RUNS; r++)); do
        one+=("$(taskset -c 0 "$BENCH" "${opts[@]}" --frames "$f" --noextra | ms_of)")
        many+=("$("$BENCH" "${opts[@]}" --frames "$f" --threads "$T" --noextra | ms_of)")
        out="$(for ((c = 0; c < T; c++)); do
            taskset -c "$c" "$BENCH" "${opts[@]}" --frames "$f" --noextra &
        done
            wait)"
        copies+=("$(printf '%s\n' "$out" | ms_of | median)")
        printf 'bench_threads: %s round %d done\n' "$sc" "$((r + 1))" >&2
    done
    m1="$(printf '%s\n' "${one[@]}" | median)"
    mt="$(printf '%s\n' "${many[@]}" | median)"
    mc="$(printf '%s\n' "${copies[@]}" | median)"
    awk -v s="$sc" -v a="$m1" -v b="$mt" -v c="$mc" -v t="$T" 'BEGIN {
        printf "| %s | %.3f | %.3f | %.2f | %.3f | %.2f |\n", s, a, b, a / b, c, t * a / c }'
done
printf '\n%s, %s processors; one-thread runs pinned to processor 0.\n' \
    "$("$BENCH" --frames 1 --warmup 0 --noextra | sed -n 's/^CONFIG .*compiler="\([^"]*\)" \(isa=[a-z0-9]*\).*/\1 \2/p')" \
    "$CPUS"
