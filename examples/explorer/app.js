// app.js - the course explorer's page: controls, URL state, canvases, the
// equation panel. The drawing is explorer.c's (phong.h in WebAssembly); this
// file only builds a scene text from the controls and shows what comes back.
"use strict";

// Errors of the page, kept for the browser test (and shown in the status line).
var pageErrors = [];
window.addEventListener("error", function (e) { pageErrors.push(String(e.message)); });
window.addEventListener("unhandledrejection", function (e) { pageErrors.push(String(e.reason)); });

// ---- the state: every control, with its default -------------------------------------

var PRESETS = { // the course's Table 1 (phong.h's phong_material_*), ka .4, kd .6, ks .4
  copper: { cd: "0.2 0.05 0.03", cs: "0.6 0.5 0.1", m: 8 },
  plastic: { cd: "0.6 0.05 0.05", cs: "1 1 1", m: 40 },
  pottery: { cd: "0.5 0.15 0.05", cs: "0.3 0.1 0.1", m: 1 }
};

// A field: key (in the URL), label, kind ("num", "vec" of three numbers,
// "sel" with options, "chk"), default, and for numbers min/max/step.
function num(key, label, def, min, max, step) {
  return { key: key, label: label, kind: "num", def: def, min: min, max: max, step: step };
}
function vec(key, label, def, nonneg) {
  return { key: key, label: label, kind: "vec", def: def, nonneg: !!nonneg };
}
function sel(key, label, def, options) {
  return { key: key, label: label, kind: "sel", def: def, options: options };
}
function chk(key, label, def) { return { key: key, label: label, kind: "chk", def: def }; }

var LIGHT_DEFAULTS = [
  { t: "directional", p: "1 1 1", c: "1 1 1", i: 0.7 },
  { t: "point", p: "2 2 3", c: "1 0.9 0.8", i: 0.8, spot: 1 },
  { t: "off", p: "-2 1 2", c: "0.6 0.7 1", i: 0.6 },
  { t: "off", p: "0 -2 2", c: "1 1 1", i: 0.5 }
];

function lightFields(k) {
  var d = LIGHT_DEFAULTS[k], p = "l" + (k + 1);
  return [
    sel(p + "t", "Type", d.t, ["off", "directional", "point"]),
    vec(p + "p", "Position (point) / direction toward it", d.p),
    vec(p + "c", "Colour c", d.c, true),
    num(p + "i", "Intensity I", d.i, 0, 10, 0.05),
    vec(p + "a", "Spot/cone axis", "-2 -2 -3"),
    chk(p + "spot", "Spot (EQ 7)", d.spot || 0),
    num(p + "se", "Spot exponent", 10, 0, 1000, 1),
    chk(p + "cone", "Cone (EQ 8-9)", 0),
    num(p + "cd", "Cone half-angle (degrees)", 25, 0, 180, 1),
    sel(p + "at", "Attenuation", "none", ["none", "EQ 10", "EQ 11"]),
    num(p + "A", "EQ 10: atten", 4, 0, 100, 0.1),
    vec(p + "q", "EQ 11: C1 C2 C3", "1 0.1 0.02", true)
  ];
}

var GROUPS = [
  { title: "Material", fields: [
    sel("preset", "Preset (Table 1)", "copper", ["copper", "plastic", "pottery"]),
    vec("cd", "Diffuse colour Cd", PRESETS.copper.cd, true),
    vec("cs", "Specular colour Cs", PRESETS.copper.cs, true),
    num("m", "Exponent m", 8, 0, 10000, 1),
    num("ka", "ka", 0.4, 0, 4, 0.05),
    num("kd", "kd", 0.6, 0, 4, 0.05),
    num("ks", "ks", 0.4, 0, 4, 0.05)] },
  { title: "Geometry and camera", fields: [
    sel("shape", "Shape", "sphere",
        ["sphere", "torus", "plane", "icosahedron", "octahedron", "prism"]),
    num("seg", "Segments", 24, 3, 256, 1),
    num("yaw", "Camera yaw (degrees)", 20, -180, 180, 1),
    num("pitch", "Camera pitch (degrees)", 15, -89, 89, 1),
    num("dist", "Camera distance", 4, 1.5, 20, 0.1)] },
  { title: "Lighting", fields: [
    vec("amb", "Ambient Ia", "0.2 0.2 0.2", true),
    sel("viewer", "Viewer", "local", ["local", "infinite"]),
    sel("spec", "Specular", "reflect", ["reflect", "blinn"])] },
  { title: "Light 1", fields: lightFields(0), light: 0 },
  { title: "Light 2", fields: lightFields(1), light: 1 },
  { title: "Light 3", fields: lightFields(2), light: 2 },
  { title: "Light 4", fields: lightFields(3), light: 3 },
  { title: "Image", fields: [
    num("size", "Size (pixels)", 200, 16, 512, 8),
    sel("samples", "Samples", "1", ["1", "4", "16"]),
    sel("errof", "Error view of", "phong", ["flat", "gouraud", "phong"])] }
];

var FIELDS = [], FIELD_OF = {};
GROUPS.forEach(function (g) { FIELDS = FIELDS.concat(g.fields); });
FIELDS.forEach(function (f) { FIELD_OF[f.key] = f; });

var state = {};
function resetState() { FIELDS.forEach(function (f) { state[f.key] = String(f.def); }); }

// ---- the URL: every value that differs from its default, in the hash ----------------

var MATERIAL_KEYS = ["cd", "cs", "m", "ka", "kd", "ks"];

function stateToHash() {
  var parts = [], other = state.preset !== "copper"; // a preset's fields always go along
  FIELDS.forEach(function (f) {
    if (state[f.key] !== String(f.def) || (other && MATERIAL_KEYS.indexOf(f.key) >= 0))
      parts.push(f.key + "=" + encodeURIComponent(state[f.key]).replace(/%20/g, "+"));
  });
  return parts.join("&");
}

function hashToState() {
  var given = {};
  resetState();
  location.hash.replace(/^#/, "").split("&").forEach(function (kv) {
    var i = kv.indexOf("="), key = kv.slice(0, i), value;
    if (i <= 0 || !Object.prototype.hasOwnProperty.call(state, key))
      return;
    try { // a malformed escape (#m=%) skips that entry, not the page
      value = decodeURIComponent(kv.slice(i + 1).replace(/\+/g, " "));
    } catch (e) {
      return;
    }
    given[key] = value.replace(/[\r\n]/g, " "); // one value, never a line of its own
  });
  // a preset first (its Table 1 values), then every field the address names
  if (given.preset && PRESETS[given.preset]) {
    var p = PRESETS[given.preset];
    state.cd = p.cd;
    state.cs = p.cs;
    state.m = String(p.m);
  }
  Object.keys(given).forEach(function (key) { state[key] = withinForm(key, given[key]); });
}

// A value from the address, held to what the form can give: a number to its
// field's range (#seg=4000 would take the page tens of seconds and gigabytes
// a frame), a choice to its options, a check box to 0 or 1. Text that is no
// number stays, for the scene's own error message.
function withinForm(key, value) {
  var f = FIELD_OF[key], x = Number(value);
  if (f.kind === "num")
    return value.trim() !== "" && isFinite(x) ? String(Math.min(f.max, Math.max(f.min, x))) : value;
  if (f.kind === "sel")
    return f.options.indexOf(value) >= 0 ? value : String(f.def);
  if (f.kind === "chk")
    return value === "1" ? "1" : "0";
  return value;
}

// ---- the scene text (render's format, examples/scene_file.h) --------------------------

function nums(s) { return String(s).trim().split(/[\s,]+/).map(Number); }
function fmt(x) { return String(Math.round(x * 1e4) / 1e4); }
function triple(s) { return nums(s).slice(0, 3).join(" "); }

function lightLine(k) {
  var p = "l" + (k + 1), t = state[p + "t"], s;
  if (t === "off")
    return "";
  if (t === "directional")
    return "light directional dir " + triple(state[p + "p"]) + " color " +
      triple(state[p + "c"]) + " intensity " + state[p + "i"] + "\n";
  s = "light point pos " + triple(state[p + "p"]) + " color " + triple(state[p + "c"]) +
    " intensity " + state[p + "i"];
  if (state[p + "spot"] === "1" || state[p + "cone"] === "1")
    s += " axis " + triple(state[p + "a"]);
  if (state[p + "spot"] === "1")
    s += " spot " + state[p + "se"];
  if (state[p + "cone"] === "1")
    s += " cone " + state[p + "cd"];
  if (state[p + "at"] === "EQ 10")
    s += " atten " + state[p + "A"];
  else if (state[p + "at"] === "EQ 11")
    s += " atten_quadratic " + triple(state[p + "q"]);
  return s + "\n";
}

function objectLine() {
  var n = Math.round(Number(state.seg)), shape = state.shape;
  if (shape === "sphere")
    return "sphere segments " + n + " rings " + Math.max(2, Math.round(n / 2));
  if (shape === "torus")
    return "torus major 1 minor 0.4 segments " + n + " rings " + Math.max(3, Math.round(n / 2));
  if (shape === "plane")
    return "plane cells " + n + " " + n;
  return "mesh " + shape + ".obj"; // the shipped OBJ files of examples/scenes
}

function sceneText() {
  var yaw = Number(state.yaw) * Math.PI / 180, pitch = Number(state.pitch) * Math.PI / 180;
  var d = Number(state.dist), k, text;
  var eye = [d * Math.cos(pitch) * Math.sin(yaw), d * Math.sin(pitch),
             d * Math.cos(pitch) * Math.cos(yaw)];
  text = "# phong.h course explorer: " + location.href.split("#")[0] + "#" + stateToHash() + "\n" +
    "size " + state.size + " " + state.size + "\n" +
    "samples " + state.samples + "\n" +
    "background 0.05 0.05 0.07\n" +
    "camera eye " + eye.map(fmt).join(" ") + " center 0 0 0 up 0 1 0 fovy 35 near 0.1 far 100\n" +
    "shading phong # the explorer draws flat, gouraud and phong\n" +
    "ambient " + triple(state.amb) + "\n" +
    "viewer " + state.viewer + "\n" +
    "specular " + state.spec + "\n";
  for (k = 0; k < 4; k++)
    text += lightLine(k);
  text += "material surface from " + state.preset + " cd " + triple(state.cd) + " cs " +
    triple(state.cs) + " m " + state.m + " ka " + state.ka + " kd " + state.kd + " ks " +
    state.ks + "\n" + objectLine() + " material surface\n";
  return text;
}

// ---- the form, built from the fields ----------------------------------------------------

// What is wrong with a control's value, in words for the student ("" when
// nothing is): a number out of the form's range or not a number, three numbers
// for a vector (non-negative for colours and EQ 11's constants).
function fieldProblem(f, input) {
  var v = input.value, x, parts;
  if (f.kind === "num") {
    x = Number(v);
    if ((input.validity && input.validity.badInput) || v.trim() === "" || !isFinite(x))
      return f.label + ": type a number from " + f.min + " to " + f.max + ".";
    if (x < f.min || x > f.max)
      return f.label + " must be from " + f.min + " to " + f.max + ", not " + v.trim() + ".";
  } else if (f.kind === "vec") {
    parts = v.trim().split(/[\s,]+/);
    if (parts.length !== 3 || parts.some(function (p) { return p === "" || !isFinite(Number(p)); }))
      return f.label + ": type three numbers, e.g. " + f.def + ".";
    if (f.nonneg && parts.some(function (p) { return Number(p) < 0; }))
      return f.label + ": each number must be 0 or more, not " + v.trim() + ".";
  }
  return "";
}

// Marks a control whose value is wrong (its message beside it, announced),
// and the views as stale while any control is.
var badFields = {};
function showProblem(f, input, problem) {
  var note = document.getElementById("p-" + f.key), views = document.getElementById("views");
  if (!note && problem) {
    note = document.createElement("span");
    note.id = "p-" + f.key;
    note.className = "problem";
    note.setAttribute("role", "alert");
    input.parentNode.appendChild(note);
    input.setAttribute("aria-describedby", note.id);
  }
  if (note)
    note.textContent = problem;
  input.setAttribute("aria-invalid", problem ? "true" : "false");
  if (problem)
    badFields[f.key] = 1;
  else
    delete badFields[f.key];
  views.classList.toggle("stale", Object.keys(badFields).length > 0);
  document.getElementById("stale").hidden = Object.keys(badFields).length === 0;
}

function makeInput(f) {
  var wrap = document.createElement("div"), id = "f-" + f.key, input, label;
  wrap.className = "field field-" + f.kind;
  label = document.createElement("label");
  label.htmlFor = id;
  label.textContent = f.label;
  if (f.kind === "sel") {
    input = document.createElement("select");
    f.options.forEach(function (o) {
      var opt = document.createElement("option");
      opt.value = opt.textContent = o;
      input.appendChild(opt);
    });
  } else {
    input = document.createElement("input");
    input.type = f.kind === "chk" ? "checkbox" : f.kind === "num" ? "number" : "text";
    if (f.kind === "num") {
      input.min = f.min;
      input.max = f.max;
      input.step = f.step;
    }
    if (f.kind === "vec") {
      input.inputMode = "decimal";
      input.pattern = "\\s*[0-9.eE+\\-]+([\\s,]+[0-9.eE+\\-]+){2}\\s*";
      input.title = "three numbers, e.g. 0.2 0.05 0.03";
    }
  }
  input.id = id;
  input.name = f.key;
  function edited() {
    var problem = fieldProblem(f, input), value;
    showProblem(f, input, problem);
    if (problem)
      return; /* the views keep the last valid values, and say so */
    value = f.kind === "chk" ? (input.checked ? "1" : "0") : input.value;
    if (value === state[f.key])
      return;
    state[f.key] = value;
    if (f.key === "preset")
      applyPreset(input.value);
    changed();
  }
  input.addEventListener(f.kind === "sel" || f.kind === "chk" ? "change" : "input", edited);
  if (f.kind === "num" || f.kind === "vec") /* keys a number field refuses fire no input event */
    input.addEventListener("keyup", edited);
  if (f.kind === "chk") {
    wrap.appendChild(input);
    wrap.appendChild(label);
  } else {
    wrap.appendChild(label);
    wrap.appendChild(input);
  }
  return wrap;
}

function buildForm() {
  var root = document.getElementById("fields");
  GROUPS.forEach(function (g) {
    var fs = document.createElement("fieldset"), lg = document.createElement("legend");
    lg.textContent = g.title;
    fs.appendChild(lg);
    g.fields.forEach(function (f) { fs.appendChild(makeInput(f)); });
    if (g.light !== undefined)
      fs.className = "light";
    root.appendChild(fs);
  });
}

function showState() {
  FIELDS.forEach(function (f) {
    var input = document.getElementById("f-" + f.key);
    if (f.kind === "chk")
      input.checked = state[f.key] === "1";
    else if (input.value !== state[f.key])
      input.value = state[f.key];
  });
  updateEnabled();
}

// A control that cannot change the picture is disabled (and so out of the tab
// order): a light's beam fields unless it is a point light, the spot exponent
// without the spot, the half-angle without the cone, each attenuation's
// constants unless it is chosen, the segments of an OBJ mesh.
function updateEnabled() {
  var k, p, point, on;
  function able(key, yes) {
    var input = document.getElementById("f-" + key);
    if (input)
      input.disabled = !yes;
  }
  for (k = 0; k < LIGHT_DEFAULTS.length; k++) {
    p = "l" + (k + 1);
    on = state[p + "t"] !== "off";
    point = state[p + "t"] === "point";
    ["p", "c", "i"].forEach(function (f) { able(p + f, on); });
    ["a", "spot", "cone", "at"].forEach(function (f) { able(p + f, point); });
    able(p + "se", point && state[p + "spot"] === "1");
    able(p + "cd", point && state[p + "cone"] === "1");
    able(p + "A", point && state[p + "at"] === "EQ 10");
    able(p + "q", point && state[p + "at"] === "EQ 11");
  }
  able("seg", ["sphere", "torus", "plane"].indexOf(state.shape) >= 0);
}

function applyPreset(name) {
  var p = PRESETS[name];
  state.cd = p.cd;
  state.cs = p.cs;
  state.m = String(p.m);
  state.ka = "0.4";
  state.kd = "0.6";
  state.ks = "0.4";
  showState();
}

// ---- drawing ----------------------------------------------------------------------------

var wasm = null, started = false, frames = 0, pending = false;
var VIEW_NAMES = ["flat", "gouraud", "phong"];

// The address follows the state once a frame, not once an event: browsers
// throttle (or refuse) replaceState calls that come as fast as a drag.
function changed() {
  updateEnabled();
  if (!pending) {
    pending = true;
    requestAnimationFrame(function () {
      pending = false;
      try {
        history.replaceState(null, "", "#" + stateToHash());
      } catch (e) { /* the picture still follows */ }
      if (wasm)
        render();
    });
  }
}

// Errors are announced; the frame counter, which changes as a control moves,
// is not (a live region that speaks every frame drowns a screen reader).
function setStatus(text, isError) {
  var el = document.getElementById("status");
  el.setAttribute("aria-live", isError ? "assertive" : "off");
  el.textContent = text;
}

function render() {
  var text = sceneText(), w, h, v, ptr, img, canvas, errof = VIEW_NAMES.indexOf(state.errof);
  if (wasm.ccall("ex_render", "number", ["string", "number"], [text, errof]) !== 0) {
    setStatus("Scene error: " + wasm.UTF8ToString(wasm._ex_message()), true);
    return;
  }
  w = wasm._ex_width();
  h = wasm._ex_height();
  for (v = 0; v < 4; v++) {
    canvas = document.getElementById("view" + v);
    canvas.width = w;
    canvas.height = h;
    img = canvas.getContext("2d").createImageData(w, h);
    if (v < 3 || wasm._ex_has_truth()) {
      ptr = wasm._ex_pixels(v);
      img.data.set(wasm.HEAPU8.subarray(ptr, ptr + w * h * 4));
    }
    canvas.getContext("2d").putImageData(img, 0, 0);
    if (v < 3)
      document.getElementById("time" + v).textContent = wasm._ex_ms(v).toFixed(2) + " ms a draw (" +
        wasm.UTF8ToString(wasm._ex_isa()) + ", mean of " + wasm._ex_draws(v) + ")";
  }
  document.getElementById("error-stats").textContent = wasm._ex_has_truth()
    ? "of " + state.errof + ": RMS " + wasm._ex_rms().toFixed(2) + ", max " +
      wasm._ex_max().toFixed(0) + " levels (black 0, white 16+)"
    : "no analytic image (it needs a sphere, a plane or the torus)";
  frames++;
  setStatus("Frame " + frames + ": " + w + "x" + h + ", " + state.samples + " sample(s)" +
            (pageErrors.length ? "; page errors: " + pageErrors.join("; ") : ""));
  document.getElementById("status").dataset.frames = String(frames);
  if (probeAt)
    probe(probeAt[0], probeAt[1]);
}

// ---- the equation at a pixel --------------------------------------------------------------

var probeAt = null;

function rgb(v) { return v.map(function (x) { return x.toFixed(4); }).join(" "); }
function swatch(c8) {
  return '<span class="swatch" style="background:rgb(' + c8.join(",") + ')"></span>';
}
function to8(x) { return Math.round(Math.min(1, Math.max(0, x)) * 255); }
function esc(s) { return String(s).replace(/&/g, "&amp;").replace(/</g, "&lt;"); }

function probeTable(r) {
  var rows = [], blinn = state.spec === "blinn", j, L;
  function row(name, what, value) {
    rows.push("<tr><th scope=row>" + name + "</th><td>" + what + "</td><td>" + value + "</td></tr>");
  }
  row("point", "p, n, v", rgb(r.p) + "<br>" + rgb(r.n) + "<br>" + rgb(r.v));
  row("ambient", "ka Cd Ia", rgb(r.ambient));
  for (j = 0; j < r.lights.length; j++) {
    L = r.lights[j];
    row("light " + (j + 1), "l; D", rgb(L.l) + "; " + (L.directional ? "&infin; (directional)"
                                                                     : L.distance.toFixed(4)));
    row("", "spot/cone &times; f(D)", L.beam.toFixed(4) + " &times; " + L.attenuation.toFixed(4));
    row("", "Ij", rgb(L.incident));
    row("", "n.l", L.beam === 0 || L.attenuation === 0 ? "(outside the spot or cone: adds nothing)"
                   : L.nl.toFixed(4) + (L.nl > 0 ? "" : " (unlit side: adds nothing)"));
    row("", (blinn ? "n.h" : "r.v") + "; ^m", L.rv.toFixed(4) + "; " + L.spec.toFixed(4));
    row("", "kd Cd Ij n.l", rgb(L.diffuse));
    row("", "ks Cs Ij spec", rgb(L.specular));
    row("", "adds", rgb(L.sum));
  }
  row("sum", "I", rgb(r.color) + " &rarr; 8-bit " + r.color8.join(" ") + " " + swatch(r.color8));
  return rows.join("");
}

function probe(x, y) {
  var r, out = [], k, size = Number(state.size);
  // whole pixels of the view only: NaN or 2^32 + 100 would reach C as 0 or 100
  if (!wasm || !Number.isInteger(x) || !Number.isInteger(y) || x < 0 || y < 0 ||
      x >= size || y >= size) {
    document.getElementById("probe-out").innerHTML =
      "<p>Pick a pixel: whole numbers from 0 to " + (size - 1) + ".</p>";
    return;
  }
  r = JSON.parse(wasm.UTF8ToString(wasm._ex_probe(x, y)));
  probeAt = [x, y];
  document.getElementById("probe-x").value = x;
  document.getElementById("probe-y").value = y;
  out.push("<p>Pixel (" + x + ", " + y + ")</p>");
  if (r.pixel) {
    out.push('<table class="pixels"><tr>' + ["flat", "gouraud", "phong", "truth"].map(function (k2) {
      return r.pixel[k2] ? "<th scope=col>" + k2 + "</th>" : "";
    }).join("") + "</tr><tr>");
    for (k in r.pixel)
      out.push("<td>" + r.pixel[k].join(" ") + " " + swatch(r.shown[k]) + "</td>");
    out.push("</tr></table><p class=note>Linear 8-bit levels (the equation's numbers, as the " +
             "sum below); the views and the swatches show them sRGB-encoded.</p>");
  }
  if (!r.hit)
    out.push("<p>No surface here (background).</p>");
  else
    out.push('<table class="terms" id="terms"><tr><th scope=col>term</th><th scope=col>what' +
             "</th><th scope=col>value (R G B)</th></tr>" + probeTable(r) + "</table>" +
             "<p class=note>The point is where the pixel's ray meets the mesh, with the normal " +
             "interpolated as Phong shading does; the rasterizer interpolates in float across " +
             "the screen, so its Phong pixel can differ from this sum by a level.</p>");
  document.getElementById("probe-out").innerHTML = out.join("");
  window.lastProbe = r;
}

// ---- camera by dragging and by keys ------------------------------------------------------

function turn(dyaw, dpitch) {
  state.yaw = String(((Number(state.yaw) + dyaw + 540) % 360) - 180);
  state.pitch = String(Math.max(-89, Math.min(89, Number(state.pitch) + dpitch)));
  showState();
  changed();
}

function pixelOf(canvas, e) {
  var b = canvas.getBoundingClientRect();
  return [Math.floor((e.clientX - b.left) * canvas.width / b.width),
          Math.floor((e.clientY - b.top) * canvas.height / b.height)];
}

function wireView(canvas) {
  var drag = null;
  canvas.addEventListener("pointerdown", function (e) {
    drag = { x: e.clientX, y: e.clientY, moved: false };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointermove", function (e) {
    var dx, dy;
    if (!drag)
      return;
    dx = e.clientX - drag.x;
    dy = e.clientY - drag.y;
    if (!drag.moved && Math.abs(dx) + Math.abs(dy) < 4)
      return;
    drag.moved = true;
    drag.x = e.clientX;
    drag.y = e.clientY;
    turn(-dx * 0.5, dy * 0.5);
  });
  canvas.addEventListener("pointerup", function (e) {
    var p;
    if (drag && !drag.moved) {
      p = pixelOf(canvas, e);
      probe(p[0], p[1]);
    }
    drag = null;
  });
  canvas.addEventListener("keydown", function (e) {
    var keys = { ArrowLeft: [-5, 0], ArrowRight: [5, 0], ArrowUp: [0, 5], ArrowDown: [0, -5] };
    if (keys[e.key]) {
      e.preventDefault();
      turn(keys[e.key][0], keys[e.key][1]);
    }
  });
}

// ---- start ---------------------------------------------------------------------------------

function start() {
  var v;
  hashToState();
  buildForm();
  showState();
  for (v = 0; v < 4; v++)
    wireView(document.getElementById("view" + v));
  document.getElementById("probe-button").addEventListener("click", function () {
    probe(Number(document.getElementById("probe-x").value),
          Number(document.getElementById("probe-y").value));
  });
  document.getElementById("reset-button").addEventListener("click", function () {
    resetState();
    showState();
    changed();
  });
  document.getElementById("scene-button").addEventListener("click", function () {
    document.getElementById("scene-text").value = sceneText();
    document.getElementById("scene-dialog").showModal();
  });
  document.getElementById("scene-close").addEventListener("click", function () {
    document.getElementById("scene-dialog").close();
  });
  started = true;
  if (wasm)
    render();
  window.addEventListener("hashchange", function () {
    if (location.hash.replace(/^#/, "") !== stateToHash()) {
      hashToState();
      showState();
      changed();
    }
  });
}

// What the browser test reads: the RGB bytes of a view, base64.
function viewRGB(v) {
  var w = wasm._ex_width(), h = wasm._ex_height(), ptr = wasm._ex_pixels(v), i, s = "";
  var px = wasm.HEAPU8.subarray(ptr, ptr + w * h * 4);
  for (i = 0; i < w * h; i++)
    s += String.fromCharCode(px[4 * i], px[4 * i + 1], px[4 * i + 2]);
  return btoa(s);
}
window.explorer = { sceneText: sceneText, viewRGB: viewRGB, errors: pageErrors,
                    probe: function (x, y) { probe(x, y); return window.lastProbe; } };

// explorer.js (emscripten) calls this once the WebAssembly module is ready.
var Module = {
  onRuntimeInitialized: function () {
    wasm = Module;
    if (started)
      render();
  },
  print: function (t) { console.log(t); },
  printErr: function (t) { console.warn(t); }
};

document.addEventListener("DOMContentLoaded", start);
