// The Cs(0) explorer of `cslens export html`: a 3-D scatter of the principal components of the
// run's Cs(0) (rotate by dragging, zoom with the wheel, pick the axes), coloured by any factor,
// with hover labels, a click that shows a point's frames, the hidden-state trajectories over time,
// and export of the view (PNG, SVG) and its coordinates (CSV). The view's state lives in the URL.
// Plain SVG, no library: every plotted point is an element of the page.
(function () {
  "use strict";
  const DATA = JSON.parse(document.getElementById("cslens-data").textContent);
  const SVGNS = "http://www.w3.org/2000/svg";
  const $ = (id) => document.getElementById(id);
  // #selftest=1 (the test suite's): after drawing, the exports' text is summarised in a hidden element #selftest.
  const SELFTEST = new URLSearchParams(location.hash.slice(1)).get("selftest") === "1";
  const SIZE = 560, SHAPES = { trained: "circle", experiment: "diamond", grid: "square", validation: "triangle" };
  const state = {
    basis: DATA.bases.length ? DATA.bases[0].name : "", x: DATA.axes[0], y: DATA.axes[1], z: DATA.axes[2], color: "tool",
    sets: Object.keys(SHAPES).filter((s) => DATA.points.some((p) => p.set === s)),
    traj: false, t: DATA.T - 1, az: 38, el: 24, zoom: 1, sel: "",
  };

  // ---- state <-> URL ------------------------------------------------------------------------
  function readHash() {
    const h = new URLSearchParams(location.hash.slice(1));
    for (const k of ["basis", "color", "sel"]) if (h.has(k)) state[k] = h.get(k);
    for (const k of ["x", "y", "z", "t", "az", "el", "zoom"]) if (h.has(k) && isFinite(+h.get(k))) state[k] = +h.get(k);
    if (h.has("sets")) state.sets = h.get("sets").split(",").filter((s) => s in SHAPES);
    if (h.has("traj")) state.traj = h.get("traj") === "1";
  }
  function writeHash() {
    const h = new URLSearchParams();
    for (const k of ["basis", "x", "y", "z", "color", "t", "az", "el", "zoom", "sel"]) h.set(k, state[k]);
    h.set("sets", state.sets.join(","));
    h.set("traj", state.traj ? "1" : "0");
    history.replaceState(null, "", "#" + h.toString());
  }

  const basis = () => DATA.bases.find((b) => b.name === state.basis) || DATA.bases[0];
  const visible = () => DATA.points.map((p, i) => i).filter((i) => state.sets.includes(DATA.points[i].set));
  const label = (p, f) => p[f] || "(none)";

  // ---- colours -----------------------------------------------------------------------------
  function colours() {
    const cats = [...new Set(DATA.points.map((p) => label(p, state.color)))].sort();
    const map = {};
    cats.forEach((c, i) => (map[c] = DATA.palette[i % DATA.palette.length]));
    return { cats, map };
  }

  // ---- projection ----------------------------------------------------------------------------
  function coords(i) {  // the chosen components of point i, at time t when trajectories are shown
    const b = basis(), row = state.traj ? b.traj[i][state.t] : b.scores[i];
    return [row[state.x - 1], row[state.y - 1], row[state.z - 1]];
  }
  function projector(extent) {
    const a = (state.az * Math.PI) / 180, e = (state.el * Math.PI) / 180;
    const s = (0.42 * SIZE * state.zoom) / extent;
    return (v) => {
      const x1 = v[0] * Math.cos(a) - v[1] * Math.sin(a), y1 = v[0] * Math.sin(a) + v[1] * Math.cos(a);
      const sx = x1, sy = v[2] * Math.cos(e) - y1 * Math.sin(e), depth = v[2] * Math.sin(e) + y1 * Math.cos(e);
      return [SIZE / 2 + s * sx, SIZE / 2 - s * sy, depth];
    };
  }
  function extentOf(ids) {
    const b = basis();
    let m = 1e-12;
    for (const i of ids) {
      const rows = state.traj ? b.traj[i] : [b.scores[i]];
      for (const r of rows) for (const c of [state.x, state.y, state.z]) m = Math.max(m, Math.abs(r[c - 1]));
    }
    return m;
  }

  function el(tag, attrs, parent) {
    const n = document.createElementNS(SVGNS, tag);
    for (const k in attrs) n.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(n);
    return n;
  }
  function marker(shape, x, y, r, attrs) {
    let d;
    if (shape === "circle") d = `M${x - r},${y}a${r},${r} 0 1,0 ${2 * r},0a${r},${r} 0 1,0 ${-2 * r},0Z`;
    else if (shape === "diamond") d = `M${x},${y - 1.4 * r}L${x + 1.4 * r},${y}L${x},${y + 1.4 * r}L${x - 1.4 * r},${y}Z`;
    else if (shape === "square") d = `M${x - r},${y - r}h${2 * r}v${2 * r}h${-2 * r}Z`;
    else d = `M${x},${y - 1.3 * r}L${x + 1.2 * r},${y + 0.9 * r}L${x - 1.2 * r},${y + 0.9 * r}Z`;
    return Object.assign({ d }, attrs);
  }
  const fmt = (v) => (Math.abs(v) < 1e-3 && v !== 0 ? v.toExponential(2) : v.toFixed(3));

  // ---- drawing -----------------------------------------------------------------------------
  function draw() {
    const svg = $("scatter");
    while (svg.firstChild) svg.removeChild(svg.firstChild);
    el("rect", { x: 0, y: 0, width: SIZE, height: SIZE, fill: "#ffffff" }, svg);
    const b = basis(), ids = visible(), ext = extentOf(ids), P = projector(ext), { map } = colours();
    // Axes through the origin (the trained mean), with the explained variance of each component.
    const axes = el("g", { class: "axes" }, svg);
    [state.x, state.y, state.z].forEach((c, k) => {
      const lo = [0, 0, 0], hi = [0, 0, 0];
      lo[k] = -ext, hi[k] = ext;
      const p0 = P(lo), p1 = P(hi);
      el("line", { x1: p0[0], y1: p0[1], x2: p1[0], y2: p1[1], stroke: "#888", "stroke-width": 1 }, axes);
      const t = el("text", { x: p1[0], y: p1[1], "font-size": 12, fill: "#333", "text-anchor": "middle", dy: -4 }, axes);
      t.textContent = `PC${c} (${(100 * b.ratio[c - 1]).toFixed(1)} %)`;
    });
    // Trajectories up to t.
    if (state.traj) {
      const g = el("g", { class: "trajectories" }, svg);
      for (const i of ids) {
        const pts = b.traj[i].slice(0, state.t + 1).map((r) => P([r[state.x - 1], r[state.y - 1], r[state.z - 1]]));
        el("polyline", { points: pts.map((q) => q[0].toFixed(1) + "," + q[1].toFixed(1)).join(" "), fill: "none",
                         stroke: map[label(DATA.points[i], state.color)], "stroke-width": 1.2, opacity: 0.6 }, g);
      }
    }
    // Points, far ones first.
    const order = ids.map((i) => [i, P(coords(i))]).sort((u, v) => u[1][2] - v[1][2]);
    const g = el("g", { class: "points" }, svg);
    for (const [i, q] of order) {
      const p = DATA.points[i], recog = p.kind !== "trained";
      const node = el("path", marker(SHAPES[p.set] || "circle", q[0], q[1], recog ? 6 : 5, {
        class: "pt", "data-i": i, fill: map[label(p, state.color)], stroke: state.sel === p.id ? "#000" : recog ? "#222" : "#fff",
        "stroke-width": state.sel === p.id ? 2.5 : 1 }), g);
      el("title", {}, node).textContent = p.name;
      node.addEventListener("mouseenter", (ev) => tooltip(i, ev));
      node.addEventListener("mousemove", (ev) => tooltip(i, ev));
      node.addEventListener("mouseleave", () => ($("tooltip").style.display = "none"));
      node.addEventListener("click", () => select(p.id));
    }
    el("text", { x: 8, y: SIZE - 8, "font-size": 11, fill: "#555" }, svg).textContent =
      `${b.title}; ${ids.length} points` + (state.traj ? `; hidden state at t = ${state.t} (${(state.t * DATA.dt).toFixed(1)} s)` : "; Cs(0)");
    legend(map);
    $("status").textContent = `${ids.length} of ${DATA.points.length} points shown`;
    writeHash();
  }

  function legend(map) {
    const box = $("legend");
    box.innerHTML = "";
    const used = new Set(visible().map((i) => label(DATA.points[i], state.color)));
    const h = document.createElement("div");
    h.className = "legend-title";
    h.textContent = state.color.replace(/_/g, " ");
    box.appendChild(h);
    for (const c of Object.keys(map).sort()) {
      if (!used.has(c)) continue;
      const row = document.createElement("div");
      row.innerHTML = `<span class="swatch" style="background:${map[c]}"></span>`;
      row.appendChild(document.createTextNode(c));
      box.appendChild(row);
    }
    const s = document.createElement("div");
    s.className = "legend-title";
    s.textContent = "marker";
    box.appendChild(s);
    for (const set of state.sets) {
      const row = document.createElement("div");
      const svg = document.createElementNS(SVGNS, "svg");
      svg.setAttribute("width", 16), svg.setAttribute("height", 16);
      el("path", marker(SHAPES[set], 8, 8, 5, { fill: "#999", stroke: "#222" }), svg);
      row.appendChild(svg);
      row.appendChild(document.createTextNode(" " + set));
      box.appendChild(row);
    }
  }

  function tooltip(i, ev) {
    const p = DATA.points[i], c = coords(i), tip = $("tooltip");
    tip.innerHTML = "";
    const lines = [p.name, `${p.kind}, ${p.set}`, `tool ${p.tool}, object ${p.object}`, `action ${p.action}, effect ${p.effect}`];
    if (p.detected_tool) lines.push(`detected: ${p.detected_tool}, ${p.detected_object_class}, ${p.detected_action} (${p.condition})`);
    lines.push(`PC${state.x} ${fmt(c[0])}, PC${state.y} ${fmt(c[1])}, PC${state.z} ${fmt(c[2])}`);
    for (const l of lines) {
      const d = document.createElement("div");
      d.textContent = l;
      tip.appendChild(d);
    }
    tip.style.display = "block";
    tip.style.left = ev.pageX + 14 + "px";
    tip.style.top = ev.pageY + 10 + "px";
  }

  function image(idx, cls) {
    const im = document.createElement("img");
    im.src = DATA.images[idx];
    im.width = DATA.W * 2, im.height = DATA.H * 2;  // the frame's own aspect
    im.className = cls;
    return im;
  }
  function select(id) {
    state.sel = state.sel === id ? "" : id;
    details();
    draw();
  }
  function details() {
    const box = $("details");
    box.innerHTML = "";
    const p = DATA.points.find((q) => q.id === state.sel);
    if (!p) {
      box.textContent = "Click a point to see its frames.";
      return;
    }
    const h = document.createElement("h3");
    h.textContent = `${p.name} (${p.set})`;
    box.appendChild(h);
    const strip = document.createElement("div");
    strip.className = "strip";
    const word = p.frames_predicted ? "predicted" : "recorded";
    p.frames.forEach((f, k) => {
      const fig = document.createElement("figure");
      fig.appendChild(image(f, p.frames_predicted ? "predicted" : "recorded"));
      const cap = document.createElement("figcaption");
      cap.textContent = `${word} t = ${DATA.steps[k]}`;
      fig.appendChild(cap);
      strip.appendChild(fig);
    });
    if (p.goal >= 0) {
      const fig = document.createElement("figure");
      fig.appendChild(image(p.goal, "given"));
      const cap = document.createElement("figcaption");
      cap.textContent = p.set === "experiment" ? "goal (given)" : "recorded final frame";
      fig.appendChild(cap);
      strip.appendChild(fig);
    }
    if (!p.frames.length && p.goal < 0) strip.textContent = "This run has no frames for this point.";
    box.appendChild(strip);
  }

  // ---- export --------------------------------------------------------------------------------
  function download(name, blob) {
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = name;
    document.body.appendChild(a);
    a.click();
    setTimeout(() => (URL.revokeObjectURL(a.href), a.remove()), 1000);
  }
  function svgText() {
    const s = $("scatter").cloneNode(true);
    s.setAttribute("xmlns", SVGNS);
    return new XMLSerializer().serializeToString(s);
  }
  function exportSvg() { download("cs0_view.svg", new Blob([svgText()], { type: "image/svg+xml" })); }
  function renderPng(done) {  // the view's SVG drawn on a canvas at twice its size
    const img = new Image();
    img.onload = () => {
      const c = document.createElement("canvas");
      c.width = 2 * SIZE, c.height = 2 * SIZE;
      const ctx = c.getContext("2d");
      ctx.scale(2, 2);
      ctx.drawImage(img, 0, 0);
      c.toBlob(done, "image/png");
    };
    img.onerror = () => done(null);
    img.src = "data:image/svg+xml;charset=utf-8," + encodeURIComponent(svgText());
  }
  function exportPng() { renderPng((b) => download("cs0_view.png", b)); }
  function csv() {  // every visible point, the shown coordinates and all components of the basis
    const b = basis(), C = b.ratio.length, q = (s) => `"${String(s).replace(/"/g, '""')}"`;
    const head = ["name", "kind", "set", "tool", "object", "action", "effect", "detected_tool", "detected_object_class",
                  "detected_action", "condition", "t", "x_PC" + state.x, "y_PC" + state.y, "z_PC" + state.z];
    for (let c = 1; c <= C; ++c) head.push("PC" + c);
    const lines = [head.join(",")];
    for (const i of visible()) {
      const p = DATA.points[i], row = state.traj ? b.traj[i][state.t] : b.scores[i];
      const v = [p.name, p.kind, p.set, p.tool, p.object, p.action, p.effect, p.detected_tool, p.detected_object_class,
                 p.detected_action, p.condition].map(q);
      v.push(state.traj ? state.t : 0, ...coords(i).map(String), ...row.map(String));
      lines.push(v.join(","));
    }
    return lines.join("\n") + "\n";
  }
  function exportCsv() { download("cs0_view.csv", new Blob([csv()], { type: "text/csv" })); }

  // ---- controls ------------------------------------------------------------------------------
  function options(select, items, value) {
    select.innerHTML = "";
    for (const [v, text] of items) {
      const o = document.createElement("option");
      o.value = v, o.textContent = text;
      if (String(v) === String(value)) o.selected = true;
      select.appendChild(o);
    }
  }
  function axisOptions() {
    const b = basis();
    for (const k of ["x", "y", "z"]) {
      state[k] = Math.min(Math.max(1, state[k]), b.ratio.length);
      options($("axis-" + k), b.ratio.map((r, c) => [c + 1, `PC${c + 1} (${(100 * r).toFixed(1)} %)`]), state[k]);
    }
  }
  function controls() {
    options($("basis"), DATA.bases.map((b) => [b.name, b.title]), state.basis);
    options($("color"), DATA.factors.map((f) => [f, f.replace(/_/g, " ")]), state.color);
    axisOptions();
    const sets = $("sets");
    for (const s of Object.keys(SHAPES)) {
      if (!DATA.points.some((p) => p.set === s)) continue;
      const l = document.createElement("label");
      const c = document.createElement("input");
      c.type = "checkbox", c.checked = state.sets.includes(s), c.value = s;
      c.addEventListener("change", () => {
        state.sets = [...sets.querySelectorAll("input:checked")].map((x) => x.value);
        draw();
      });
      l.appendChild(c);
      l.appendChild(document.createTextNode(" " + s + " (" + DATA.points.filter((p) => p.set === s).length + ")"));
      sets.appendChild(l);
    }
    $("basis").addEventListener("change", (e) => ((state.basis = e.target.value), axisOptions(), draw()));
    $("color").addEventListener("change", (e) => ((state.color = e.target.value), draw()));
    for (const k of ["x", "y", "z"]) $("axis-" + k).addEventListener("change", (e) => ((state[k] = +e.target.value), draw()));
    const slider = $("time");
    slider.max = DATA.T - 1, slider.value = state.t;
    $("traj").checked = state.traj;
    const showTime = () => ($("time-label").textContent = `t = ${state.t} (${(state.t * DATA.dt).toFixed(1)} s)`);
    showTime();
    $("traj").addEventListener("change", (e) => ((state.traj = e.target.checked), draw()));
    slider.addEventListener("input", (e) => ((state.t = +e.target.value), (state.traj = true), ($("traj").checked = true), showTime(), draw()));
    let timer = null;
    $("play").addEventListener("click", () => {
      if (timer) return clearInterval(timer), (timer = null), ($("play").textContent = "play");
      state.traj = true, ($("traj").checked = true);
      if (state.t >= DATA.T - 1) state.t = 0;
      $("play").textContent = "pause";
      timer = setInterval(() => {
        state.t = Math.min(DATA.T - 1, state.t + 2);
        slider.value = state.t, showTime(), draw();
        if (state.t >= DATA.T - 1) clearInterval(timer), (timer = null), ($("play").textContent = "play");
      }, 60);
    });
    $("reset").addEventListener("click", () => ((state.az = 38), (state.el = 24), (state.zoom = 1), draw()));
    $("export-png").addEventListener("click", exportPng);
    $("export-svg").addEventListener("click", exportSvg);
    $("export-csv").addEventListener("click", exportCsv);
    // Drag rotates, the wheel zooms.
    const svg = $("scatter");
    let drag = null;
    svg.addEventListener("mousedown", (e) => (drag = [e.clientX, e.clientY, state.az, state.el]));
    window.addEventListener("mouseup", () => (drag = null));
    window.addEventListener("mousemove", (e) => {
      if (!drag) return;
      state.az = drag[2] - (e.clientX - drag[0]) * 0.5;
      state.el = Math.max(-90, Math.min(90, drag[3] + (e.clientY - drag[1]) * 0.5));
      draw();
    });
    svg.addEventListener("wheel", (e) => {
      e.preventDefault();
      state.zoom = Math.max(0.2, Math.min(20, state.zoom * Math.exp(-e.deltaY * 0.001)));
      draw();
    }, { passive: false });
  }

  readHash();
  if (!DATA.bases.some((b) => b.name === state.basis) && DATA.bases.length) state.basis = DATA.bases[0].name;
  if (!DATA.factors.includes(state.color)) state.color = DATA.factors[0];
  state.t = Math.max(0, Math.min(DATA.T - 1, state.t));
  if (!DATA.bases.length) {
    $("status").textContent = "This run has too few trained tasks for a PCA.";
  } else {
    controls();
    details();
    draw();
  }
  if (SELFTEST) {
    const summary = {
      csv_rows: csv().trim().split("\n").length - 1,
      svg_points: (svgText().match(/class="pt"/g) || []).length,
      details_images: document.querySelectorAll("#details img").length,
      selected: DATA.points.some((q) => q.id === state.sel),
      trajectories: document.querySelectorAll("#scatter polyline").length,
      hash: location.hash,
    };
    renderPng((b) => {
      summary.png_bytes = b ? b.size : 0;
      const pre = document.createElement("pre");
      pre.id = "selftest";
      pre.hidden = true;
      pre.textContent = JSON.stringify(summary);
      document.body.appendChild(pre);
      document.body.dataset.status = "ready";
    });
  } else {
    document.body.dataset.status = "ready";
  }
})();
