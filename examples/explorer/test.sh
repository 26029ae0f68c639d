#!/bin/sh
# test.sh [OUT_DIR] - the course explorer's browser test: builds the page
# (build.sh) and the native render, then drives headless Chromium through
# chromedriver (browser_test.py says what it checks) and saves a screenshot
# at 1280x800 as OUT_DIR/explorer.png. OUT_DIR defaults to build/explorer-test.
# Needs emscripten, chromium and chromium-driver (Debian packages) and python3.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-"$root/build/explorer-test"}
mkdir -p "$out"
out=$(cd "$out" && pwd)

"$here/build.sh" "$out/page"

# The native side: render, with the span kernels the CPU picks (SSE2, AVX2 or
# AVX-512 on x86; the page runs the SIMD128 ones: the same bits, as phong.h's
# manual says under OPTIONS). CC may hold a command and its arguments.
cc=${CC:-cc}
# shellcheck disable=SC2086 # $cc split on purpose
$cc -std=c99 -O2 -Wall -Wextra -Werror -pthread -I"$root" -I"$root/examples" \
    "$root/examples/render.c" "$root/examples/phong_impl.c" -lm -o "$out/render"

# explorer.c natively, warnings as errors, run once on a scene of its own.
# shellcheck disable=SC2086
$cc -std=c99 -O2 -Wall -Wextra -Wpedantic -Wshadow -Werror -I"$root" -I"$root/examples" \
    "$here/explorer.c" -lm -o "$out/explorer"
printf 'size 32 32\nlight directional dir 1 1 1\nsphere material copper\n' >"$out/native.scene"
"$out/explorer" "$out/native.scene" >/dev/null

python3 "$here/browser_test.py" "$out/page" "$out/render" "$out"
