#!/bin/sh
# build.sh [OUT_DIR] - builds the course explorer page into OUT_DIR
# (default: build/explorer under the repository): index.html, style.css,
# app.js, and explorer.js (the C program compiled by emcc, its WebAssembly
# embedded, the shipped OBJ meshes inside). Nothing is fetched at run time,
# so the page opens straight from disk or from any static web server.
# Needs emcc (Debian: apt-get install emscripten).
set -eu

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-"$root/build/explorer"}

# Debian's emcc runs its JavaScript optimizer under whatever `node` is on
# PATH; a node that is not Debian's does not see Debian's acorn module. Point
# NODE_PATH at the folder that holds it (found through dpkg, not a fixed path).
if command -v dpkg >/dev/null 2>&1; then
    acorn_pkg=$(dpkg -L node-acorn 2>/dev/null | grep '/acorn/package\.json$' | head -n 1 || true)
    if [ -n "$acorn_pkg" ]; then
        modules=$(dirname "$(dirname "$acorn_pkg")")
        NODE_PATH="$modules${NODE_PATH:+:$NODE_PATH}"
        export NODE_PATH
    fi
fi

# Clang ignores phong.h's "#pragma float_control(push/pop)" on wasm (it
# warns); the "clang fp contract(off)" between them still holds, and wasm has
# no fused multiply-add to contract into anyway.
mkdir -p "$out"
out=$(cd "$out" && pwd) # absolute: the build runs in examples/
cd "$root/examples"
# SIMD128 (4-lane span kernels) unless SIMD=0: the plain-C page, for comparison.
simd=-msimd128
[ "${SIMD:-1}" = 0 ] && simd=
# shellcheck disable=SC2086 # $simd empty or one flag
emcc -std=c99 -O2 $simd -Wall -Wextra -Wpedantic -Wshadow -Werror -Wno-ignored-pragmas -I.. -I. \
    explorer/explorer.c -o "$out/explorer.js" \
    -sSINGLE_FILE=1 -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=web \
    -sEXPORTED_FUNCTIONS=_ex_render,_ex_message,_ex_width,_ex_height,_ex_ms,_ex_draws,_ex_isa,_ex_has_truth,_ex_rms,_ex_max,_ex_pixels,_ex_probe,_malloc,_free \
    -sEXPORTED_RUNTIME_METHODS=ccall,UTF8ToString,HEAPU8 \
    --embed-file scenes/icosahedron.obj@/scenes/icosahedron.obj \
    --embed-file scenes/octahedron.obj@/scenes/octahedron.obj \
    --embed-file scenes/prism.obj@/scenes/prism.obj
cp explorer/index.html explorer/style.css explorer/app.js "$out/"
echo "build.sh: wrote $out/index.html"
