#!/usr/bin/env python3
"""browser_test.py PAGE_DIR RENDER OUT_DIR - the course explorer in headless
Chromium, driven through chromedriver's WebDriver HTTP protocol (standard
library only; test.sh builds what it needs and runs it).

Checks, with a state given in the URL:
  1. the first frame comes, with no page or console errors, drawn with the
     SIMD128 kernels (the plain-C ones where SIMD=0 built the page);
  2. the flat, Gouraud and Phong views are the bytes the native `render`
     draws from the page's own scene file (with `shading` set per view);
  3. a click on a pixel shows the equation there: the ambient term plus the
     lights' sums, added in float as phong_shade adds them, is the shown
     colour exactly; each light's diffuse + specular is its sum to float
     rounding; the shown pixels are the views' pixels; the colour at the
     ray's hit is the Phong pixel within one 8-bit level (the rasterizer
     interpolates n and p in float on screen, the probe in double at the hit);
  4. a control (the exponent m) and the keyboard (an arrow key on a view)
     change the picture and the URL;
  5. at phone width (390 px) nothing overflows sideways;
and saves a screenshot at 1280x800 (OUT_DIR/explorer.png).
"""
import re
import base64
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

# Plastic, three lights (a cone with EQ 11 attenuation on the second), 4 samples, 160 pixels.
STATE = ("preset=plastic&cd=0.6+0.05+0.05&cs=1+1+1&m=40&yaw=30&size=160&samples=4"
         "&l2at=EQ+11&l2cone=1&l3t=point")
CLICK = (80, 70)  # a pixel on the sphere, in the 160 x 160 views


def fail(msg):
    print("browser test: FAIL: " + msg)
    sys.exit(1)


class Driver:
    """The few WebDriver commands the test needs (W3C protocol over HTTP)."""

    def __init__(self, port):
        self.base = "http://127.0.0.1:%d" % port
        self.sid = None

    def call(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=120) as r:
                return json.loads(r.read().decode())["value"]
        except urllib.error.HTTPError as e:
            fail("%s %s: %s" % (method, path, e.read().decode()[:500]))

    def session(self, chromium):
        args = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1280,800", "--hide-scrollbars"]
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:loggingPrefs": {"browser": "ALL"},
            "goog:chromeOptions": {"binary": chromium, "args": args}}}}
        self.sid = self.call("POST", "/session", caps)["sessionId"]

    def s(self, path):
        return "/session/%s%s" % (self.sid, path)

    def js(self, script, *args):
        return self.call("POST", self.s("/execute/sync"), {"script": script, "args": list(args)})

    def element(self, css):
        v = self.call("POST", self.s("/element"), {"using": "css selector", "value": css})
        return list(v.values())[0]

    def actions(self, seq):
        self.call("POST", self.s("/actions"), {"actions": seq})
        self.call("DELETE", self.s("/actions"))

    def wait(self, script, what, timeout=60):
        end = time.time() + timeout
        while time.time() < end:
            if self.js(script):
                return
            time.sleep(0.1)
        fail("timed out waiting for " + what)


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def read_ppm(path):
    """W, H and the RGB bytes of a binary PPM (the header as render writes it:
    four tokens, one whitespace byte before the pixels, no comments)."""
    with open(path, "rb") as f:
        data = f.read()
    tokens, i = [], 0
    while len(tokens) < 4:
        while data[i:i + 1].isspace():
            i += 1
        j = i
        while not data[j:j + 1].isspace():
            j += 1
        tokens.append(data[i:j])
        i = j
    if tokens[0] != b"P6" or tokens[3] != b"255":
        fail(path + " is not an 8-bit PPM")
    return int(tokens[1]), int(tokens[2]), data[i + 1:]


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def frames(d):
    return int(d.js("return Number(document.getElementById('status').dataset.frames || 0);"))


def compare_native(d, render, work):
    """The three views against render's PPM of the page's scene file."""
    text = d.js("return explorer.sceneText();")
    here = os.path.dirname(os.path.abspath(__file__))
    for obj in ("icosahedron.obj", "octahedron.obj", "prism.obj"):
        shutil.copy(os.path.join(here, "..", "scenes", obj), work)
    native = {}
    for v, mode in enumerate(("flat", "gouraud", "phong")):
        scene = os.path.join(work, mode + ".scene")
        with open(scene, "w") as f:
            f.write(text.replace("shading phong #", "shading %s #" % mode))
        out = os.path.join(work, mode + ".ppm")
        subprocess.run([render, "--threads", "1", scene, out], check=True,
                       stdout=subprocess.DEVNULL)
        w, h, want = read_ppm(out)
        got = base64.b64decode(d.js("return explorer.viewRGB(arguments[0]);", v))
        if len(got) != len(want):
            fail("%s view: %d bytes, native %d" % (mode, len(got), len(want)))
        diff = [abs(a - b) for a, b in zip(got, want) if a != b]
        if diff:
            fail("%s view: %d of %d bytes differ from native render (max %d)" %
                 (mode, len(diff), len(want), max(diff)))
        print("browser test: %s view = native render, %dx%d, all %d bytes" %
              (mode, w, h, len(want)))
        native[mode] = (w, want)
    return native


def check_probe(d, native):
    canvas = d.element("#view2")
    rect = d.call("GET", d.s("/element/%s/rect" % canvas))
    scale = rect["width"] / 160.0
    # pointer to the centre of pixel CLICK (offsets from the element's centre)
    x = int(round((CLICK[0] + 0.5) * scale - rect["width"] / 2))
    y = int(round((CLICK[1] + 0.5) * scale - rect["height"] / 2))
    d.actions([{"type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
                "actions": [{"type": "pointerMove", "origin": {"element-6066-11e4-a52e-4f735466cecf":
                                                               canvas}, "x": x, "y": y},
                            {"type": "pointerDown", "button": 0},
                            {"type": "pointerUp", "button": 0}]}])
    d.wait("return !!window.lastProbe;", "the equation panel")
    r = d.js("return window.lastProbe;")
    if [r["x"], r["y"]] != list(CLICK):
        fail("clicked pixel %s, panel shows (%d, %d)" % (CLICK, r["x"], r["y"]))
    if not r["hit"]:
        fail("the clicked pixel shows no surface")
    # light 1 of the page's scene is directional: its distance is shown as infinite
    panel = d.js("return document.getElementById('probe-out').textContent;")
    if not r["lights"][0].get("directional") or "\u221e (directional)" not in panel:
        fail("light 1 (directional) does not show an infinite distance")
    for mode, (w, px) in native.items():
        i = 3 * (CLICK[1] * w + CLICK[0])
        if r["shown"][mode] != list(px[i:i + 3]):
            fail("panel's %s pixel as shown %s, the view has %s" % (mode, r["shown"][mode],
                                                                   list(px[i:i + 3])))
    for k in range(3):
        # the panel prints floats with 9 digits: f32 gives back their bits;
        # the lights' sums add from zero, then to the ambient term
        acc = 0.0
        for L in r["lights"]:
            acc = f32(acc + f32(L["sum"][k]))
            ds = f32(f32(L["diffuse"][k]) + f32(L["specular"][k]))
            if abs(ds - f32(L["sum"][k])) > 4 * 2.0 ** -23 * ds:
                fail("light: diffuse + specular %r, sum %r" % (ds, L["sum"][k]))
        acc = f32(f32(r["ambient"][k]) + acc)
        if acc != f32(r["color"][k]):
            fail("channel %d: ambient + lights = %r, panel's sum %r" % (k, acc, r["color"][k]))
        c8 = int(min(1.0, max(0.0, r["color"][k])) * 255.0 + 0.5)
        if c8 != r["color8"][k]:
            fail("channel %d: 8-bit of the sum %d, panel %d" % (k, c8, r["color8"][k]))
        if abs(c8 - r["pixel"]["phong"][k]) > 1:
            fail("channel %d: the sum's level %d, the Phong pixel %d" %
                 (k, c8, r["pixel"]["phong"][k]))
    print("browser test: panel at %s: %d lights, sum %s = 8-bit %s, Phong pixel %s" %
          (CLICK, len(r["lights"]), r["color"], r["color8"], r["pixel"]["phong"]))


def check_mesh_probe(d, page):
    """An OBJ mesh without normals (the icosahedron, the prism): the panel lights the mean
    normals the Gouraud and Phong views were drawn with, so its sum is every covered interior
    pixel's Phong value within one level (one sample: no edge blends)."""
    for shape in ("icosahedron", "prism"):
        before = d.js("return Number(document.getElementById('status').dataset.frames || 0);")
        d.call("POST", d.s("/url"),
               {"url": "file://%s/index.html#shape=%s&size=64&samples=1&yaw=30" % (page, shape)})
        d.wait("return Number(document.getElementById('status').dataset.frames || 0) != %d;"
               % before, "the %s frame" % shape)
        r = d.js("""var out = [], x, y, p;
                   for (y = 2; y < 62; y += 3) for (x = 2; x < 62; x += 3) {
                     p = explorer.probe(x, y);
                     if (p.hit) out.push([p.color8, p.pixel.phong]);
                   }
                   return out;""")
        worst = max([abs(a - b) for c8, px in r for a, b in zip(c8, px)] or [0])
        near = sum(1 for c8, px in r if max(abs(a - b) for a, b in zip(c8, px)) <= 1)
        # silhouette pixels of the probe grid may see another facet than the pixel centre
        if not r or near < 0.95 * len(r):
            fail("%s: the panel's sum is within one level of the Phong pixel at %d of %d "
                 "probed pixels (worst %d)" % (shape, near, len(r), worst))
        print("browser test: %s panel within one level of the Phong view at %d of %d pixels"
              % (shape, near, len(r)))


def check_enabled(d):
    """Controls that cannot change the picture are disabled: light 1 is directional (no axis,
    spot or attenuation), light 2 a point light with EQ 11 (its C1 C2 C3 on, EQ 10's constant
    off), light 4 off (not even its colour)."""
    got = d.js("""return ['l1a', 'l1at', 'l2at', 'l2q', 'l2A', 'l2cd', 'l4c'].map(function (k) {
                    return document.getElementById('f-' + k).disabled; });""")
    want = [True, True, False, False, True, False, True]
    if got != want:
        fail("disabled controls l1a l1at l2at l2q l2A l2cd l4c: %s, expected %s" % (got, want))
    print("browser test: the controls that cannot change the picture are disabled")


def check_preset_url(d, page):
    """An address naming only a preset gets that preset's Table 1 values, and the address the
    page writes back names them, so it reproduces the view alone."""
    before = d.js("return Number(document.getElementById('status').dataset.frames || 0);")
    d.call("POST", d.s("/url"), {"url": "file://%s/index.html#preset=pottery" % page})
    d.wait("return Number(document.getElementById('status').dataset.frames || 0) != %d;" % before,
           "the pottery frame")
    text = d.js("return explorer.sceneText();")
    if "cd 0.5 0.15 0.05" not in text or "cs 0.3 0.1 0.1" not in text:
        fail("#preset=pottery drew another material:\n" + text)
    d.wait("return location.hash.indexOf('cd=0.5') >= 0;", "the preset's fields in the address")
    print("browser test: #preset=pottery draws Table 1's pottery, and the address names its fields")


def check_exact_models(d, page):
    """The error view has its exact image under Blinn's specular and the infinite viewer too,
    and for the torus, and the Phong view's error there is as small as under the reflection
    vector on the sphere."""
    seen = []
    for tail in ["", "&spec=blinn", "&viewer=infinite", "&spec=blinn&viewer=infinite",
                 "&shape=torus&seg=96"]:
        before = frames(d)
        d.call("POST", d.s("/url"), {"url": "file://%s/index.html#errof=phong%s"
                                     % (page, tail or "&shape=sphere")})
        d.wait("return Number(document.getElementById('status').dataset.frames || 0) != %d;"
               % before, "the frame of " + (tail or "the reflection vector"))
        text = d.js("return document.getElementById('error-stats').textContent;")
        m = re.match(r"of phong: RMS ([0-9.]+)", text)
        if not m:
            fail("%s: no exact image: %r" % (tail or "reflect", text))
        seen.append(float(m.group(1)))
    if max(seen) > 2.0 * max(seen[0], 0.05):
        fail("Phong's RMS error against the exact image: %s (reflect, Blinn, infinite, both, "
             "the torus)" % seen)
    print("browser test: the exact image exists under Blinn, the infinite viewer and for the "
          "torus; Phong's RMS error %s levels (reflect, Blinn, infinite, both, torus)" % seen)


def check_url_limits(d, page):
    """An address past the form's limits is held to them: #seg=4000&size=1024 would take the page
    tens of seconds and gigabytes a frame; it draws 256 segments at 512 pixels, and an option the
    form does not offer falls back to the default."""
    before = d.js("return Number(document.getElementById('status').dataset.frames || 0);")
    d.call("POST", d.s("/url"),
           {"url": "file://%s/index.html#seg=4000&size=1024&samples=16&yaw=-999&shape=cube" % page})
    d.wait("return Number(document.getElementById('status').dataset.frames || 0) != %d;" % before,
           "the frame of the clamped address")
    text = d.js("return explorer.sceneText();")
    for want in ("sphere segments 256 rings 128", "size 512 512", "samples 16"):
        if want not in text:
            fail("an address past the form's limits drew, without '%s':\n%s" % (want, text))
    print("browser test: an address past the form's limits is held to them (256 segments, 512 px)")


def check_changes(d):
    before, n = d.js("return explorer.viewRGB(2);"), frames(d)
    m = d.element("#f-m")
    d.call("POST", d.s("/element/%s/clear" % m), {})
    d.call("POST", d.s("/element/%s/value" % m), {"text": "4"})
    d.wait("return Number(document.getElementById('status').dataset.frames) > %d && "
           "location.hash.indexOf('m=4&') >= 0;" % n, "a frame after changing m")
    after = d.js("return explorer.viewRGB(2);")
    if after == before:
        fail("changing m left the Phong view unchanged")
    n = frames(d)
    view = d.element("#view2")
    d.call("POST", d.s("/element/%s/click" % view), {})
    n = frames(d)
    yaw = d.js("return document.getElementById('f-yaw').value;")
    d.actions([{"type": "key", "id": "keys", "actions": [{"type": "keyDown", "value": "\uE012"},
                                                         {"type": "keyUp", "value": "\uE012"}]}])
    d.wait("return Number(document.getElementById('status').dataset.frames) > %d;" % n,
           "a frame after an arrow key")
    if d.js("return document.getElementById('f-yaw').value;") == yaw:
        fail("the arrow key did not turn the camera")
    if d.js("return explorer.viewRGB(2);") == after:
        fail("the arrow key left the Phong view unchanged")
    print("browser test: m = 4 and an arrow key each redrew the views and changed the URL")


def check_bad_value(d):
    """A value the scene cannot take marks its own control with what is allowed, says the views
    are stale and keeps them; the next wrong value gets its own message; a good one clears it."""
    m = d.element("#f-m")
    n = frames(d)
    before = d.js("return explorer.viewRGB(2);")
    for text, want in [("-3", "must be from 0 to 10000, not -3"), ("abc", "type a number")]:
        d.call("POST", d.s("/element/%s/clear" % m), {})
        d.call("POST", d.s("/element/%s/value" % m), {"text": text})
        note = d.js("var e = document.getElementById('p-m'); return e ? e.textContent : '';")
        if want not in note or d.js("return document.getElementById('f-m')"
                                    ".getAttribute('aria-invalid');") != "true":
            fail("m = %s: the control says %r" % (text, note))
        if d.js("return document.getElementById('stale').hidden;") or \
                frames(d) != n or d.js("return explorer.viewRGB(2);") != before:
            fail("m = %s: the views did not keep the last picture, marked stale" % text)
    d.call("POST", d.s("/element/%s/clear" % m), {})
    d.call("POST", d.s("/element/%s/value" % m), {"text": "8"})
    d.wait("return Number(document.getElementById('status').dataset.frames) > %d;" % n,
           "a frame after a good m")
    if d.js("return document.getElementById('p-m').textContent;") or \
            not d.js("return document.getElementById('stale').hidden;"):
        fail("a good m left the control or the views marked")
    print("browser test: m = -3 and m = abc each mark their control with what is allowed and "
          "the views stale; m = 8 clears both")


def check_errors(d):
    errors = d.js("return explorer.errors;")
    if errors:
        fail("page errors: %s" % errors)
    logs = d.call("POST", d.s("/se/log"), {"type": "browser"}) or []
    bad = [e["message"] for e in logs if e.get("level") in ("SEVERE", "WARNING")]
    if bad:
        fail("console: %s" % sorted(set(bad))[:5])


def start_browser():
    """chromedriver on a free port and a headless Chromium session through it:
    the driver's process (the caller terminates it) and the Driver."""
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver_bin = shutil.which("chromedriver")
    if not chromium or not driver_bin:
        fail("needs chromium and chromedriver (Debian: apt-get install chromium chromium-driver)")
    port = free_port()
    proc = subprocess.Popen([driver_bin, "--port=%d" % port], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    d = Driver(port)
    for _ in range(100):
        try:
            if d.call("GET", "/status").get("ready"):
                break
        except (urllib.error.URLError, ConnectionError):
            pass
        time.sleep(0.1)
    d.session(chromium)
    return proc, d


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    page, render, out = [os.path.abspath(a) for a in sys.argv[1:]]
    proc, d = start_browser()
    work = tempfile.mkdtemp(prefix="explorer-test-")
    try:
        d.call("POST", d.s("/url"), {"url": "file://%s/index.html#%s" % (page, STATE)})
        d.wait("return Number(document.getElementById('status').dataset.frames || 0) >= 1;",
               "the first frame")
        check_errors(d)
        isa = d.js("return wasm.UTF8ToString(wasm._ex_isa());")
        want = "c" if os.environ.get("SIMD", "1") == "0" else "simd128"
        if isa != want:
            fail("the page draws with %s kernels, expected %s (build.sh's SIMD)" % (isa, want))
        print("browser test: the page's span kernels: %s" % isa)
        native = compare_native(d, render, work)
        check_probe(d, native)
        check_enabled(d)
        check_changes(d)
        check_bad_value(d)
        check_mesh_probe(d, page)
        check_preset_url(d, page)
        check_url_limits(d, page)
        check_exact_models(d, page)
        d.call("POST", d.s("/window/rect"), {"width": 390, "height": 844})
        wide = d.js("return document.documentElement.scrollWidth - window.innerWidth;")
        if wide > 0:
            fail("at 390 px wide the page is %d px too wide" % wide)
        # a viewport of 1280 x 800: the window is that plus its frame
        d.call("POST", d.s("/window/rect"), {"width": 1280, "height": 800})
        extra = d.js("return [window.outerWidth - window.innerWidth, "
                     "window.outerHeight - window.innerHeight];")
        d.call("POST", d.s("/window/rect"), {"width": 1280 + extra[0], "height": 800 + extra[1]})
        d.call("POST", d.s("/url"), {"url": "file://%s/index.html#%s" % (page, STATE)})
        d.call("POST", d.s("/refresh"), {})
        d.wait("return Number(document.getElementById('status').dataset.frames || 0) >= 1;",
               "the first frame again")
        d.js("explorer.probe(%d, %d);" % CLICK)
        png = base64.b64decode(d.call("GET", d.s("/screenshot")))
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "explorer.png"), "wb") as f:
            f.write(png)
        check_errors(d)
        d.call("DELETE", d.s(""))
        print("browser test: screenshot %s; all checks passed" % os.path.join(out, "explorer.png"))
    finally:
        proc.terminate()
        proc.wait()
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
