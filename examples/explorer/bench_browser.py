#!/usr/bin/env python3
"""bench_browser.py PAGE_A PAGE_B [ROUNDS] - the explorer's drawing time in
headless Chromium, two builds of the page side by side: each round loads
PAGE_A, then PAGE_B, at the same state (the environment's STATE, an address state of
the page; by default its own scene at 512 x 512 and one sample: a copper
sphere of 24 segments, a directional and a spot light), draws it three
more times (the first frame runs code the engine has not optimised yet) and
reads the time of one draw of each view as the page measures it (ex_ms: the
mean of as many draws as fill 10 ms, clear and resolve included). Prints each page's
median over the rounds, and A's time over B's. The pages: build.sh DIR
(SIMD128) and SIMD=0 build.sh DIR (plain C); README.md gives the commands.
"""
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from browser_test import start_browser  # noqa: E402

STATE = os.environ.get("STATE", "size=512&samples=1")  # the page's address state
VIEWS = ("flat", "gouraud", "phong")


def one_load(d, page):
    """The page's ms a draw of each view, and its instruction set."""
    d.call("POST", d.s("/url"), {"url": "file://%s/index.html#%s" % (page, STATE)})
    d.wait("return Number(document.getElementById('status').dataset.frames || 0) >= 1;",
           "the first frame of " + page)
    # The first frame runs code the engine has not optimised yet: the scene
    # is drawn three more times, and the last is read.
    return d.js("var t = explorer.sceneText(), k;"
                "for (k = 0; k < 3; k++) wasm.ccall('ex_render', 'number', "
                "['string', 'number'], [t, 2]);"
                "return [[wasm._ex_ms(0), wasm._ex_ms(1), wasm._ex_ms(2)], "
                "wasm.UTF8ToString(wasm._ex_isa())];")


def main():
    if len(sys.argv) not in (3, 4):
        print(__doc__)
        return 2
    pages = [os.path.abspath(a) for a in sys.argv[1:3]]
    rounds = int(sys.argv[3]) if len(sys.argv) == 4 else 5
    proc, d = start_browser()
    try:
        ms = [[[] for _ in VIEWS] for _ in pages]
        isa = ["", ""]
        for _ in range(rounds):
            for p, page in enumerate(pages):
                times, isa[p] = one_load(d, page)
                for v in range(len(VIEWS)):
                    ms[p][v].append(times[v])
        d.call("DELETE", d.s(""))
    finally:
        proc.terminate()
        proc.wait()
    print("state %s, %d rounds, median ms a draw" % (STATE, rounds))
    print("%-8s %14s %14s %8s" % ("view", "A " + isa[0], "B " + isa[1], "A/B"))
    for v, name in enumerate(VIEWS):
        a, b = statistics.median(ms[0][v]), statistics.median(ms[1][v])
        print("%-8s %14.3f %14.3f %8.2f" % (name, a, b, a / b))
    return 0


if __name__ == "__main__":
    sys.exit(main())
