#!/usr/bin/env bash
# bench_compare.sh - phong.h (build/bench) against Mesa's llvmpipe (the peer
# benchmark bench_osmesa, OSMesa) on the standard "spheres" scene, side by side.
#
#   examples/bench_compare.sh PEER_DIR          (or PEER_DIR=... examples/bench_compare.sh)
#
# PEER_DIR holds the peer's bench_osmesa.c, scene.h and Makefile. It is copied
# to a temporary directory and built there (make), so it may be read-only.
# Needs Debian's libosmesa6-dev; without it the script says so and exits 0.
#
# Environment:
#   BENCH        our benchmark (default: build/bench of this repository)
#   RUNS         process runs per configuration (default 3); each program's
#                ms_med (median ms per frame) is collected per run and the
#                table shows the median over runs, with min-max
#   SEGS         sphere segment counts (default "64 256 1024")
#   MODES        shading modes (default "flat gouraud phong")
#   W, H         image size (default 1024 x 1024)
#   FRAMES       timed frames per run (default 50 for seg <= 64, 30 up to 256, 15 above)
#   WARMUP       untimed frames per run (default 3)
#   SCENE_FLAGS  extra scene flags for both programs, e.g. "--spot --point"
#   THREADS      thread count of the extra row set (default 2; 0 skips it):
#                ours with --threads THREADS and Mesa with LP_NUM_THREADS=THREADS
#
# Runs are interleaved: for each run, every configuration is measured as
# ours, Mesa, ours with THREADS threads, Mesa with THREADS threads, so slow
# drifts of a shared machine hit all four alike. Mesa runs with LP_NUM_THREADS=0 (llvmpipe renders in
# the calling thread). Progress goes to stderr, the markdown report to stdout.
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PEER_DIR="${1:-${PEER_DIR:-}}"
BENCH="${BENCH:-$REPO/build/bench}"
RUNS="${RUNS:-3}"
SEGS="${SEGS:-64 256 1024}"
MODES="${MODES:-flat gouraud phong}"
W="${W:-1024}"
H="${H:-1024}"
WARMUP="${WARMUP:-3}"
SCENE_FLAGS="${SCENE_FLAGS:-}"
THREADS="${THREADS:-2}"

note() { printf '%s\n' "$*" >&2; }

if [ -z "$PEER_DIR" ]; then
    note "bench_compare: no peer directory given (pass it as \$1 or PEER_DIR); nothing to compare."
    exit 0
fi
if [ ! -f "$PEER_DIR/bench_osmesa.c" ] || [ ! -f "$PEER_DIR/scene.h" ]; then
    note "bench_compare: $PEER_DIR has no bench_osmesa.c / scene.h; nothing to compare."
    exit 0
fi

have_osmesa() {
    if command -v dpkg-query >/dev/null 2>&1 &&
        dpkg-query -W -f='${Status}' libosmesa6-dev 2>/dev/null | grep -q 'ok installed'; then
        return 0
    fi
    printf '#include <GL/osmesa.h>\n' | "${CC:-cc}" -E -x c - >/dev/null 2>&1
}
if ! have_osmesa; then
    note "bench_compare: Mesa's OSMesa headers are missing; install them with"
    note "    apt-get install libosmesa6-dev"
    note "and run this again. (Skipping the comparison.)"
    exit 0
fi

if [ ! -x "$BENCH" ]; then
    note "bench_compare: $BENCH not found; build it first:"
    note "    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build"
    exit 1
fi

TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
cp -Rp "$PEER_DIR" "$TMP/peer"
chmod -R u+w "$TMP/peer"
if ! make -C "$TMP/peer" bench_osmesa >"$TMP/make.log" 2>&1; then
    cat "$TMP/make.log" >&2
    note "bench_compare: building bench_osmesa failed"
    exit 1
fi
MESA="$TMP/peer/bench_osmesa"

frames_for() {
    if [ -n "${FRAMES:-}" ]; then
        echo "$FRAMES"
    elif [ "$1" -le 64 ]; then
        echo 50
    elif [ "$1" -le 256 ]; then
        echo 30
    else
        echo 15
    fi
}

# field NAME < RESULT line
field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p"; }

declare -A MS COV
GL_RENDERER="" OUR_CONFIG=""

# run KEY CMD...: runs CMD, keeps ms_med (appended to MS[KEY]) and covered
run() {
    local key="$1" out line
    shift
    if ! out="$("$@" 2>&1)"; then
        printf '%s\n' "$out" >&2
        note "bench_compare: failed: $*"
        exit 1
    fi
    line="$(printf '%s\n' "$out" | grep '^RESULT' | head -n 1)"
    if [ -z "$line" ]; then
        printf '%s\n' "$out" >&2
        note "bench_compare: no RESULT line from: $*"
        exit 1
    fi
    MS[$key]="${MS[$key]:-} $(printf '%s\n' "$line" | field ms_med)"
    COV[$key]="$(printf '%s\n' "$line" | field covered)"
    if [ -z "$GL_RENDERER" ]; then
        GL_RENDERER="$(printf '%s\n' "$out" | sed -n 's/^GL_RENDERER=//; s/ | GL_VERSION=/, /p' |
            head -n 1)"
    fi
    if [ -z "$OUR_CONFIG" ]; then
        OUR_CONFIG="$(printf '%s\n' "$out" | sed -n 's/^CONFIG //p' | head -n 1)"
    fi
    note "  $key: $(printf '%s\n' "$line" | field ms_med) ms"
}

# stats "v1 v2 ...": prints "median min max"
stats() {
    # shellcheck disable=SC2086 # split the list on purpose
    printf '%s\n' $1 | sort -g | awk '{ v[NR] = $1 }
        END { m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2;
              printf "%.3f %.3f %.3f\n", m, v[1], v[NR] }'
}

loadavg() { cut -d ' ' -f 1-3 /proc/loadavg 2>/dev/null || echo unknown; }
LOAD_START="$(loadavg)"
case "$LOAD_START" in
0.[0-4]*) ;;
*) note "bench_compare: note: the machine is busy (load average $LOAD_START); expect noise" ;;
esac
START=$SECONDS
for ((run_i = 1; run_i <= RUNS; run_i++)); do
    note "run $run_i/$RUNS"
    for seg in $SEGS; do
        f="$(frames_for "$seg")"
        common=(--seg "$seg" --w "$W" --h "$H" --frames "$f" --warmup "$WARMUP")
        for mode in $MODES; do
            # shellcheck disable=SC2086 # SCENE_FLAGS is a list of flags
            run "$seg/$mode/ours" "$BENCH" "${common[@]}" --mode "$mode" $SCENE_FLAGS --noextra
            # shellcheck disable=SC2086
            run "$seg/$mode/mesa" env LP_NUM_THREADS=0 "$MESA" "${common[@]}" --mode "$mode" \
                $SCENE_FLAGS
            if [ "$THREADS" -gt 0 ]; then
                # shellcheck disable=SC2086
                run "$seg/$mode/ours$THREADS" "$BENCH" "${common[@]}" --mode "$mode" $SCENE_FLAGS \
                    --threads "$THREADS" --noextra
                # shellcheck disable=SC2086
                run "$seg/$mode/mesa$THREADS" env LP_NUM_THREADS="$THREADS" "$MESA" "${common[@]}" \
                    --mode "$mode" $SCENE_FLAGS
            fi
        done
    done
done
ELAPSED=$((SECONDS - START))

# ---- the report ------------------------------------------------------------------
cpu="$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -n 1)"
cache="$(dirname "$BENCH")/CMakeCache.txt"
cmake_var() { sed -n "s/^$1:[A-Z]*=//p" "$cache" 2>/dev/null | head -n 1; }
mesa_cc="$(grep -m 1 -- '-o bench_osmesa' "$TMP/make.log" || true)"

echo "## phong.h vs Mesa llvmpipe (OSMesa), scene \"spheres\" at ${W}x${H}"
echo
echo "- machine: $(nproc) CPUs, ${cpu:-unknown CPU}, $(uname -sr);" \
    "load average $LOAD_START at the start, $(loadavg) at the end"
echo "- ours: $(basename "$BENCH") ($OUR_CONFIG)"
if [ -f "$cache" ]; then
    bt="$(cmake_var CMAKE_BUILD_TYPE)"
    cflags="$(cmake_var CMAKE_C_FLAGS)"
    if [ -n "$bt" ]; then
        cflags="$cflags $(cmake_var "CMAKE_C_FLAGS_$(printf '%s' "$bt" | tr '[:lower:]' '[:upper:]')")"
    fi
    cflags="$(printf '%s' "$cflags" | sed 's/^ *//; s/ *$//')"
    echo "  - CMake: CMAKE_BUILD_TYPE=${bt:-none}, C flags: ${cflags:-none}"
fi
echo "- mesa: ${GL_RENDERER:-unknown renderer}, LP_NUM_THREADS=0" \
    "(built: ${mesa_cc:-up to date in the peer directory})"
echo "- per run: --w $W --h $H --warmup $WARMUP --frames (seg 64: $(frames_for 64)," \
    "256: $(frames_for 256), 1024: $(frames_for 1024))${SCENE_FLAGS:+ $SCENE_FLAGS};" \
    "$RUNS interleaved process runs; each cell: median over runs of ms_med (min-max); ${ELAPSED}s"
echo
echo "| seg | mode | ours ms (min-max) | mesa ms (min-max) | mesa/ours | covered ours / mesa |"
echo "|----:|------|------------------:|------------------:|----------:|--------------------:|"
for seg in $SEGS; do
    for mode in $MODES; do
        read -r om omin omax <<<"$(stats "${MS[$seg/$mode/ours]}")"
        read -r mm mmin mmax <<<"$(stats "${MS[$seg/$mode/mesa]}")"
        ratio="$(awk -v a="$mm" -v b="$om" 'BEGIN { printf "%.2f", a / b }')"
        printf '| %s | %s | %s (%s-%s) | %s (%s-%s) | %s | %s / %s |\n' "$seg" "$mode" \
            "$om" "$omin" "$omax" "$mm" "$mmin" "$mmax" "$ratio" \
            "${COV[$seg/$mode/ours]}" "${COV[$seg/$mode/mesa]}"
    done
done
if [ "$THREADS" -gt 0 ]; then
    echo
    echo "$THREADS threads: ours with --threads $THREADS (a staged job: vertex and setup parts," \
        "$THREADS bands as tiles) against ours single-threaded, and Mesa with LP_NUM_THREADS=$THREADS:"
    echo
    echo "| seg | mode | ours 1 thread ms | ours $THREADS threads ms (min-max) | speedup |" \
        "mesa $THREADS threads ms (min-max) | mesa/ours at $THREADS threads |"
    echo "|----:|------|-----------------:|----------------------------:|--------:|" \
        "----------------------------:|------:|"
    for seg in $SEGS; do
        for mode in $MODES; do
            read -r om omin omax <<<"$(stats "${MS[$seg/$mode/ours]}")"
            read -r tm tmin tmax <<<"$(stats "${MS[$seg/$mode/ours$THREADS]}")"
            read -r mm mmin mmax <<<"$(stats "${MS[$seg/$mode/mesa$THREADS]}")"
            ratio="$(awk -v a="$om" -v b="$tm" 'BEGIN { printf "%.2f", a / b }')"
            mratio="$(awk -v a="$mm" -v b="$tm" 'BEGIN { printf "%.2f", a / b }')"
            printf '| %s | %s | %s | %s (%s-%s) | %s | %s (%s-%s) | %s |\n' "$seg" "$mode" \
                "$om" "$tm" "$tmin" "$tmax" "$ratio" "$mm" "$mmin" "$mmax" "$mratio"
        done
    done
fi
