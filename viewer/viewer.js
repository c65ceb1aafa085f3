// SPDX-License-Identifier: BSD-3-Clause
// The gvdtg replay viewer page: map canvas (pan, zoom, layers, hover), timeline, side panel.
// The map is an offscreen image of one pixel per cell, updated only where a cycle changed cells;
// every frame draws that image scaled, then the vector layers on top.
"use strict";

(() => {
  const $ = (id) => document.getElementById(id);
  const canvas = $("map"), ctx = canvas.getContext("2d");
  const slider = $("slider"), playBtn = $("play"), speedSel = $("speed"), clockEl = $("clock");
  const tooltip = $("tooltip"), message = $("message");
  const layerIds = ["gvd", "topo", "regions", "frontiers", "target", "trajectory"];

  // How a named layer of the replay is drawn. A name not listed here gets the default of its
  // kind and a checkbox of its own. `toggle`: the checkbox that shows it; `order`: layers with a
  // lower order are drawn first (under the others); circles with `disk` are drawn with their
  // radius, those with `dot` as a dot of that many px (with both: a dot when the radius is 0).
  const LAYER_STYLES = {
    circles: {
      gvd_nodes: { toggle: "gvd", order: 0, disk: true, fill: "rgba(90, 170, 255, 0.10)", stroke: "rgba(90, 170, 255, 0.55)", lineWidth: 1, text: (n, c) => nodeText(n, c) },
      topo_nodes: { toggle: "topo", order: 2, dot: 3.5, dotFill: "#21c46b", label: "topological node" },
    },
    polylines: {
      edges: { toggle: "topo", order: 1, stroke: "rgba(60, 200, 120, 0.9)", lineWidth: 1.5 },
      regions: { toggle: "regions", order: 0, stroke: "rgba(255, 215, 90, 0.75)", lineWidth: 2 },
    },
  };
  const DEFAULT_STYLES = {
    circles: { order: 3, disk: true, dot: 3, fill: "rgba(255, 170, 60, 0.12)", stroke: "rgba(255, 170, 60, 0.8)", lineWidth: 1, dotFill: "#ffaa3c" },
    polylines: { order: 3, stroke: "rgba(205, 150, 255, 0.85)", lineWidth: 1.5 },
  };
  let layerList = [];  // the file's layers in the order they first appear: {kind, name, style, toggle}
  let drawList = [];   // the same in drawing order

  const BACKGROUND = "#1e2127";
  // RGBA as little-endian uint32 (ABGR in memory) per cell state: unknown, free, occupied.
  const CELL_COLOURS = [rgba(112, 117, 128), rgba(238, 238, 232), rgba(24, 24, 28)];
  function rgba(r, g, b) { return (255 << 24) | (b << 16) | (g << 8) | r; }

  let model = null;
  let image = null, imageCtx = null, imageData = null, pixels = null;
  let view = { zoom: 1, panX: 0, panY: 0 };   // screen = image pixel · zoom + pan (CSS px)
  let clock = 0;          // simulated time shown [s]
  let playing = false, lastFrame = 0;
  let hover = null;       // {x, y, text} in CSS px
  let drawQueued = false;
  let markerScreen = null;  // where the robot marker was last drawn (for the test hook)
  // The map layer: the map image drawn at the current view, screen-sized, kept between frames.
  const base = document.createElement("canvas"), baseCtx = base.getContext("2d");
  let baseValid = false, baseKey = "";

  const hook = { loaded: false, error: null, draws: 0 };
  window.gvdtgViewer = hook;

  // ---- loading ----

  function load(text, name) {
    try {
      model = parseReplay(text);
    } catch (e) {
      showError(`${name}: ${e.message}`);
      return;
    }
    if (model.cycles.length === 0) {
      showError(`${name}: the replay has no planning cycle`);
      return;
    }
    const w = model.width, h = model.height;
    image = document.createElement("canvas");
    image.width = w;
    image.height = h;
    imageCtx = image.getContext("2d");
    imageData = imageCtx.createImageData(w, h);
    pixels = new Uint32Array(imageData.data.buffer);
    baseValid = false;
    setUpLayers();
    model.seek(0);
    paintCells(0, 0, w - 1, h - 1);
    slider.max = String(model.cycles.length - 1);
    slider.value = "0";
    slider.disabled = false;
    playBtn.disabled = false;
    clock = model.cycles[0].t;
    message.hidden = true;
    fit();
    renderRun(name);
    hook.loaded = true;
    hook.error = null;
    update();
  }

  function showError(text) {
    message.hidden = false;
    message.textContent = "error: " + text;
    hook.error = text;
  }

  $("file").addEventListener("change", (ev) => {
    const f = ev.target.files[0];
    if (!f) return;
    message.hidden = false;
    message.textContent = `loading ${f.name}…`;
    f.text().then((t) => load(t, f.name), (e) => showError(e.message));
  });

  const param = new URLSearchParams(location.search).get("replay");
  if (param) {
    message.textContent = `loading ${param}…`;
    fetch(param)
      .then((r) => (r.ok ? r.text() : Promise.reject(new Error(`HTTP ${r.status}`))))
      .then((t) => load(t, param), (e) => showError(`${param}: ${e.message}`));
  }

  // The drawing order and the checkboxes of the file's layers: known names join their checkbox,
  // other names get one each; a known checkbox no layer of the file uses is hidden.
  function setUpLayers() {
    for (const el of document.querySelectorAll("#layers .named-layer")) el.remove();
    layerList = [];
    const used = new Set();
    for (const kind of ["circles", "polylines"]) {
      const names = kind === "circles" ? model.circleNames : model.polylineNames;
      names.forEach((name, k) => {
        const style = LAYER_STYLES[kind][name] || DEFAULT_STYLES[kind];
        const toggle = style.toggle || addToggle(kind, name, k);
        used.add(toggle);
        layerList.push({ kind, name, style, toggle, rank: layerList.length });
      });
    }
    drawList = [...layerList].sort((a, b) => a.style.order - b.style.order || a.rank - b.rank);
    for (const id of ["gvd", "topo", "regions"]) $("layer-" + id).parentElement.hidden = !used.has(id);
  }

  function addToggle(kind, name, k) {
    const id = `${kind}-${k}`;
    const label = document.createElement("label"), box = document.createElement("input");
    label.className = "named-layer";
    box.type = "checkbox";
    box.id = "layer-" + id;
    box.checked = true;
    box.addEventListener("change", () => { hover = null; tooltip.hidden = true; requestDraw(); });
    label.append(box, " " + name);
    label.title = `${kind === "circles" ? "circle" : "polyline"} layer '${name}'`;
    $("layers").append(label);
    return id;
  }

  function layerItems(l) { return l.kind === "circles" ? model.circleLayer(l.name) : model.polylineLayer(l.name); }
  function drawnAsDisk(style, n) { return style.disk && (!style.dot || n[3] > 0); }

  // ---- the map image ----

  // Repaints the cells of the box (cell coordinates, inclusive); row 0 is the map's bottom.
  function paintCells(x0, y0, x1, y1) {
    const w = model.width, h = model.height, map = model.map;
    for (let y = y0; y <= y1; ++y) {
      const row = (h - 1 - y) * w;
      const src = y * w;
      for (let x = x0; x <= x1; ++x) pixels[row + x] = CELL_COLOURS[map[src + x]];
    }
    imageCtx.putImageData(imageData, 0, 0, x0, h - 1 - y1, x1 - x0 + 1, y1 - y0 + 1);
    // The screen-sized map layer: repaint only where these cells land (clipped, so it matches a
    // full repaint pixel for pixel); a whole-map change or a new view repaints it all in draw().
    if (!baseValid) return;
    if (x1 - x0 + 1 === w && y1 - y0 + 1 === h) { baseValid = false; return; }
    const dpr = window.devicePixelRatio || 1;
    const bx0 = Math.floor((view.panX + view.zoom * x0) * dpr) - 1, by0 = Math.floor((view.panY + view.zoom * (h - 1 - y1)) * dpr) - 1;
    const bx1 = Math.ceil((view.panX + view.zoom * (x1 + 1)) * dpr) + 1, by1 = Math.ceil((view.panY + view.zoom * (h - y0)) * dpr) + 1;
    baseCtx.save();
    baseCtx.beginPath();
    baseCtx.rect(bx0, by0, bx1 - bx0, by1 - by0);
    baseCtx.clip();
    paintBase();
    baseCtx.restore();
  }

  // The map image onto the map layer at the current view (device px).
  function paintBase() {
    const dpr = window.devicePixelRatio || 1;
    baseCtx.setTransform(1, 0, 0, 1, 0, 0);
    baseCtx.fillStyle = BACKGROUND;
    baseCtx.fillRect(0, 0, base.width, base.height);
    baseCtx.imageSmoothingEnabled = false;
    baseCtx.setTransform(dpr, 0, 0, dpr, 0, 0);
    baseCtx.drawImage(image, view.panX, view.panY, view.zoom * model.width, view.zoom * model.height);
    baseCtx.setTransform(1, 0, 0, 1, 0, 0);
  }

  function seek(k) {
    const r = model.seek(k);
    if (r.full) paintCells(0, 0, model.width - 1, model.height - 1);
    else if (r.box) paintCells(r.box.x0, r.box.y0, r.box.x1, r.box.y1);
  }

  // ---- view transform ----

  function cssSize() { return { w: canvas.clientWidth, h: canvas.clientHeight }; }
  function fit() {
    const s = cssSize();
    view.zoom = 0.96 * Math.min(s.w / model.width, s.h / model.height);
    view.panX = 0.5 * (s.w - view.zoom * model.width);
    view.panY = 0.5 * (s.h - view.zoom * model.height);
  }
  function sx(x) { return view.panX + view.zoom * (x - model.origin.x) / model.resolution; }
  function sy(y) { return view.panY + view.zoom * (model.height - (y - model.origin.y) / model.resolution); }
  function metres(m) { return view.zoom * m / model.resolution; }
  function worldAt(px, py) {
    return {
      x: model.origin.x + model.resolution * (px - view.panX) / view.zoom,
      y: model.origin.y + model.resolution * (model.height - (py - view.panY) / view.zoom),
    };
  }

  new ResizeObserver(() => {
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.round(canvas.clientWidth * dpr));
    canvas.height = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (model && !hook.userMoved) fit();
    requestDraw();
  }).observe($("view"));

  let drag = null;
  canvas.addEventListener("mousedown", (e) => { drag = { x: e.clientX, y: e.clientY, panX: view.panX, panY: view.panY }; });
  window.addEventListener("mouseup", () => { drag = null; });
  canvas.addEventListener("mousemove", (e) => {
    const r = canvas.getBoundingClientRect();
    const px = e.clientX - r.left, py = e.clientY - r.top;
    if (drag && model) {
      view.panX = drag.panX + e.clientX - drag.x;
      view.panY = drag.panY + e.clientY - drag.y;
      hook.userMoved = true;
      requestDraw();
      return;
    }
    updateHover(px, py);
  });
  canvas.addEventListener("mouseleave", () => { hover = null; tooltip.hidden = true; requestDraw(); });
  canvas.addEventListener("wheel", (e) => {
    if (!model) return;
    e.preventDefault();
    const r = canvas.getBoundingClientRect();
    const px = e.clientX - r.left, py = e.clientY - r.top;
    const f = Math.pow(1.0015, -e.deltaY);
    const z = Math.min(200, Math.max(0.05, view.zoom * f));
    view.panX = px - (px - view.panX) * (z / view.zoom);
    view.panY = py - (py - view.panY) * (z / view.zoom);
    view.zoom = z;
    hook.userMoved = true;
    requestDraw();
  }, { passive: false });
  canvas.addEventListener("dblclick", () => { if (model) { fit(); hook.userMoved = false; requestDraw(); } });

  // ---- timeline ----

  function current() { return model.cycles[model.cur]; }
  function endTime() {
    const last = model.cycles[model.cycles.length - 1].t;
    const traj = model.traj;
    return traj.length ? Math.max(last, traj[traj.length - 4]) : last;
  }
  function stepTo(k) {
    if (!model) return;
    k = Math.max(0, Math.min(model.cycles.length - 1, k));
    seek(k);
    clock = model.cycles[k].t;
    update();
  }
  function setPlaying(on) {
    playing = on && !!model;
    playBtn.textContent = playing ? "⏸" : "▶";
    if (playing) {
      if (clock >= endTime()) stepTo(0);
      lastFrame = performance.now();
      requestAnimationFrame(tick);
    }
  }
  function tick(now) {
    if (!playing) return;
    const dt = Math.min(0.25, (now - lastFrame) / 1000);
    lastFrame = now;
    clock = Math.min(endTime(), clock + dt * Number(speedSel.value));
    const k = model.cycleAt(clock);
    if (k !== model.cur) seek(k);
    update();
    if (clock >= endTime()) setPlaying(false);
    else requestAnimationFrame(tick);
  }
  playBtn.addEventListener("click", () => setPlaying(!playing));
  slider.addEventListener("input", () => { setPlaying(false); stepTo(Number(slider.value)); });
  document.addEventListener("keydown", (e) => {
    if (!model || e.target.tagName === "SELECT") return;
    if (e.key === "ArrowRight" || e.key === "ArrowLeft") {
      e.preventDefault();
      setPlaying(false);
      stepTo(model.cur + (e.key === "ArrowRight" ? 1 : -1));
    } else if (e.key === " ") {
      e.preventDefault();
      setPlaying(!playing);
    } else if (e.key === "Home" || e.key === "End") {
      e.preventDefault();
      stepTo(e.key === "Home" ? 0 : model.cycles.length - 1);
    }
  });
  for (const id of layerIds) $("layer-" + id).addEventListener("change", () => { hover = null; tooltip.hidden = true; requestDraw(); });
  function shown(id) { return $("layer-" + id).checked; }

  // ---- drawing ----

  function requestDraw() {
    if (drawQueued) return;
    drawQueued = true;
    requestAnimationFrame(() => { drawQueued = false; draw(); });
  }

  function update() {
    slider.value = String(model.cur);
    const c = current();
    clockEl.textContent = `cycle ${model.cur + 1}/${model.cycles.length}  t = ${clock.toFixed(1)} s  coverage ${(100 * c.coverage).toFixed(1)} %`;
    renderCycle(c);
    renderTarget(c);
    renderStages(c);
    drawCoverage();
    requestDraw();
  }

  function polyline(flat, from = 0, step = 2) {
    ctx.beginPath();
    for (let k = from; k + 1 < flat.length; k += step) {
      const x = sx(flat[k]), y = sy(flat[k + 1]);
      if (k === from) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
    }
    ctx.stroke();
  }

  function draw() {
    const t0 = performance.now();
    const dpr = window.devicePixelRatio || 1;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = BACKGROUND;
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    if (!model) return;
    const key = [canvas.width, canvas.height, view.zoom, view.panX, view.panY, dpr].join(",");
    if (!baseValid || key !== baseKey) {
      base.width = canvas.width;
      base.height = canvas.height;
      paintBase();
      baseValid = true;
      baseKey = key;
    }
    ctx.drawImage(base, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const c = current();
    ctx.lineJoin = "round";

    const boundary = model.header.boundary;
    if (boundary && boundary.length >= 3) {
      ctx.strokeStyle = "#c800c8";
      ctx.lineWidth = 2;
      polyline(boundary.flat().concat(boundary[0]));
    }
    for (const l of drawList) if (shown(l.toggle)) drawLayer(l);
    if (shown("trajectory")) {
      const last = model.trajIndexAt(clock);
      if (last > 0) {
        ctx.strokeStyle = "#e8590c";
        ctx.lineWidth = 2;
        ctx.beginPath();
        for (let i = 0; i <= last; ++i) {
          const x = sx(model.traj[4 * i + 1]), y = sy(model.traj[4 * i + 2]);
          if (i === 0) ctx.moveTo(x, y);
          else ctx.lineTo(x, y);
        }
        ctx.stroke();
      }
    }
    if (shown("frontiers")) {
      ctx.fillStyle = "#ff3bd4";
      const f = c.frontiers;
      for (let k = 0; k + 1 < f.length; k += 2) {
        ctx.beginPath();
        ctx.arc(sx(f[k]), sy(f[k + 1]), 4, 0, 2 * Math.PI);
        ctx.fill();
      }
    }
    if (shown("target")) {
      if (c.path.length >= 4) {
        ctx.strokeStyle = "#ffd54a";
        ctx.lineWidth = 2;
        ctx.setLineDash([6, 4]);
        polyline(c.path);
        ctx.setLineDash([]);
      }
      ctx.strokeStyle = "#ffd54a";
      ctx.lineWidth = 1.5;
      c.runners_up.forEach((t, k) => {
        ctx.beginPath();
        ctx.arc(sx(t.x), sy(t.y), 6, 0, 2 * Math.PI);
        ctx.stroke();
        ctx.fillStyle = "#ffd54a";
        ctx.font = "10px sans-serif";
        ctx.fillText(String(k + 2), sx(t.x) + 7, sy(t.y) - 5);
      });
      if (c.chosen) star(sx(c.chosen.x), sy(c.chosen.y), 9, "#ffd54a");
      ctx.strokeStyle = "#ff4d4d";
      ctx.lineWidth = 2;
      const b = c.blacklisted;
      for (let k = 0; k + 1 < b.length; k += 2) {
        const x = sx(b[k]), y = sy(b[k + 1]);
        ctx.beginPath();
        ctx.moveTo(x - 4, y - 4); ctx.lineTo(x + 4, y + 4);
        ctx.moveTo(x + 4, y - 4); ctx.lineTo(x - 4, y + 4);
        ctx.stroke();
      }
    }
    // What the planner does not know, in runs with faults: people walking about (orange disks)
    // and the doors closed now (red bars across the opening).
    if (c.movers) {
      ctx.fillStyle = "rgba(255, 140, 0, 0.8)";
      for (let k = 0; k + 2 < c.movers.length; k += 3) {
        ctx.beginPath();
        ctx.arc(sx(c.movers[k]), sy(c.movers[k + 1]), Math.max(3, metres(c.movers[k + 2])), 0, 2 * Math.PI);
        ctx.fill();
      }
    }
    if (c.closed_doors) {
      ctx.strokeStyle = "#e0102f";
      ctx.lineWidth = Math.max(3, metres(0.1));
      for (let k = 0; k + 3 < c.closed_doors.length; k += 4) {
        ctx.beginPath();
        ctx.moveTo(sx(c.closed_doors[k]), sy(c.closed_doors[k + 1]));
        ctx.lineTo(sx(c.closed_doors[k + 2]), sy(c.closed_doors[k + 3]));
        ctx.stroke();
      }
    }
    // The robot, always drawn: a disk with a heading tick.
    const p = model.poseAt(clock, c);
    const rx = sx(p.x), ry = sy(p.y), rr = Math.max(5, metres(0.105));
    ctx.fillStyle = "#00d5ff";
    ctx.strokeStyle = "#003844";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.arc(rx, ry, rr, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(rx, ry);
    ctx.lineTo(rx + 1.8 * rr * Math.cos(p.yaw), ry - 1.8 * rr * Math.sin(p.yaw));
    ctx.stroke();
    markerScreen = { x: rx * dpr, y: ry * dpr };
    if (hover && hover.ring) {
      ctx.strokeStyle = "#ffffff";
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(hover.ring.x, hover.ring.y, hover.ring.r, 0, 2 * Math.PI);
      ctx.stroke();
    }
    hook.draws++;
    hook.drawMs = performance.now() - t0;
  }

  function drawLayer(l) {
    const st = l.style;
    if (l.kind === "polylines") {
      ctx.strokeStyle = st.stroke;
      ctx.lineWidth = st.lineWidth;
      for (const e of layerItems(l).values()) polyline(e);
      return;
    }
    for (const n of layerItems(l).values()) {
      ctx.beginPath();
      if (drawnAsDisk(st, n)) {
        ctx.fillStyle = st.fill;
        ctx.strokeStyle = st.stroke;
        ctx.lineWidth = st.lineWidth;
        ctx.arc(sx(n[1]), sy(n[2]), Math.max(1, metres(n[3])), 0, 2 * Math.PI);
        ctx.fill();
        ctx.stroke();
      } else {
        ctx.fillStyle = st.dotFill;
        ctx.arc(sx(n[1]), sy(n[2]), st.dot, 0, 2 * Math.PI);
        ctx.fill();
      }
    }
  }

  function star(x, y, r, colour) {
    ctx.fillStyle = colour;
    ctx.strokeStyle = "#000";
    ctx.lineWidth = 1;
    ctx.beginPath();
    for (let k = 0; k < 10; ++k) {
      const a = -Math.PI / 2 + (k * Math.PI) / 5, rad = k % 2 === 0 ? r : 0.45 * r;
      if (k === 0) ctx.moveTo(x + rad * Math.cos(a), y + rad * Math.sin(a));
      else ctx.lineTo(x + rad * Math.cos(a), y + rad * Math.sin(a));
    }
    ctx.closePath();
    ctx.fill();
    ctx.stroke();
  }

  // ---- hover ----

  const f3 = (v) => Number(v).toFixed(3);
  // A candidate's terms are whatever its planner wrote ({name: value}, units alongside), in order.
  // A term without a unit that is whole (a count such as N) is shown as an integer.
  const termValue = (t, name) => {
    const v = t.terms[name];
    return !(t.units && t.units[name]) && Number.isInteger(v) ? String(v) : f3(v);
  };
  function costText(t) {
    const units = t.units || {};
    const terms = Object.keys(t.terms).map((name) => `${name} = ${termValue(t, name)}${units[name] ? " " + units[name] : ""}`);
    return `${terms.join("  ")}${t.note ? `\n${t.note}` : ""}\nC = ${f3(t.total)}`;
  }
  function candidateOf(c, nodeId) {
    if (c.chosen && c.chosen.id === nodeId) return { rank: 1, t: c.chosen };
    const k = c.runners_up.findIndex((t) => t.id === nodeId);
    return k >= 0 ? { rank: k + 2, t: c.runners_up[k] } : null;
  }
  // The GVD node at a frontier (gvdtg's frontiers are the centres of its frontier GVD nodes).
  function gvdAt(x, y) {
    for (const n of model.circleLayer("gvd_nodes").values()) if (Math.abs(n[1] - x) < 1e-6 && Math.abs(n[2] - y) < 1e-6) return n;
    return null;
  }
  function circleText(l, n, c) {
    if (l.style.text) return l.style.text(n, c);
    const s = `${l.style.label || l.name} ${n[0]}  (${f3(n[1])}, ${f3(n[2])})`;
    return n[3] > 0 && drawnAsDisk(l.style, n) ? `${s}\nradius ${f3(n[3])} m` : s;
  }
  function nodeText(n, c) {
    let s = `GVD node ${n[0]}  (${f3(n[1])}, ${f3(n[2])})\nradius ${f3(n[3])} m`;
    const cand = candidateOf(c, n[0]);
    if (cand) s += `\n${cand.rank === 1 ? "chosen target" : "runner-up #" + cand.rank}\n` + costText(cand.t);
    return s;
  }

  function updateHover(px, py) {
    if (!model) return;
    const c = current();
    const near = (x, y) => Math.hypot(sx(x) - px, sy(y) - py) <= 8;
    let found = null;
    if (shown("target")) {
      const all = (c.chosen ? [c.chosen] : []).concat(c.runners_up);
      all.forEach((t, k) => {
        if (!found && near(t.x, t.y)) {
          const rank = c.chosen ? k + 1 : k + 2;
          found = { x: t.x, y: t.y, text: `${rank === 1 ? "chosen target" : "runner-up #" + rank}  (id ${t.id})\n${costText(t)}` };
        }
      });
    }
    if (!found && shown("frontiers")) {
      const f = c.frontiers;
      for (let k = 0; k + 1 < f.length && !found; k += 2) {
        if (!near(f[k], f[k + 1])) continue;
        const n = gvdAt(f[k], f[k + 1]);
        let text = `frontier ${k / 2}  (${f3(f[k])}, ${f3(f[k + 1])})`;
        if (n) {
          text += `\n` + nodeText(n, c);
          if (!candidateOf(c, n[0])) text += "\nno cost terms: not among the cheapest candidates this cycle";
        }
        found = { x: f[k], y: f[k + 1], text };
      }
    }
    // Circles: first a dot near the cursor (the top layer first), then the smallest disk under it.
    const circles = drawList.filter((l) => l.kind === "circles" && shown(l.toggle)).reverse();
    for (const l of circles) {
      if (found) break;
      for (const n of layerItems(l).values()) {
        if (!drawnAsDisk(l.style, n) && near(n[1], n[2])) { found = { x: n[1], y: n[2], text: circleText(l, n, c) }; break; }
      }
    }
    if (!found) {
      const w = worldAt(px, py);
      let best = null, bestLayer = null;
      for (const l of circles) {
        for (const n of layerItems(l).values()) {
          if (!drawnAsDisk(l.style, n)) continue;
          const d = Math.hypot(n[1] - w.x, n[2] - w.y);
          if (near(n[1], n[2]) || d <= n[3]) if (!best || n[3] < best[3]) { best = n; bestLayer = l; }
        }
      }
      if (best) found = { x: best[1], y: best[2], r: best[3], text: circleText(bestLayer, best, c) };
    }
    if (!found) {
      if (hover) { hover = null; tooltip.hidden = true; requestDraw(); }
      return;
    }
    hover = { ring: { x: sx(found.x), y: sy(found.y), r: found.r ? Math.max(6, metres(found.r)) : 9 } };
    tooltip.textContent = found.text;
    tooltip.hidden = false;
    const box = canvas.getBoundingClientRect();
    tooltip.style.left = Math.min(px + 14, box.width - tooltip.offsetWidth - 4) + "px";
    tooltip.style.top = Math.min(py + 14, box.height - tooltip.offsetHeight - 4) + "px";
    requestDraw();
  }

  // ---- side panel ----

  function esc(s) { return String(s).replace(/[&<>]/g, (ch) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;" })[ch]); }

  function renderRun(name) {
    const h = model.header, e = model.end;
    $("run").innerHTML =
      `<table><tr><td>file</td><td>${esc(name)}</td></tr>` +
      `<tr><td>map · planner · seed</td><td>${esc(h.map)} · ${esc(h.planner)} · ${h.seed}</td></tr>` +
      `<tr><td>grid</td><td>${h.width} × ${h.height} @ ${h.resolution} m</td></tr>` +
      `<tr><td>outcome</td><td>${esc(e.end_reason)}${e.success ? " (success)" : ""}</td></tr>` +
      `<tr><td>coverage · time</td><td>${e.coverage !== undefined ? (100 * e.coverage).toFixed(1) + " %" : "?"} · ${e.exploration_time_s !== undefined ? e.exploration_time_s.toFixed(1) + " s" : "?"}</td></tr></table>`;
  }

  function renderCycle(c) {
    $("cycle").innerHTML =
      `<table><tr><td>cycle · t</td><td>${c.i} · ${c.t.toFixed(1)} s</td></tr>` +
      `<tr><td>status</td><td>${esc(c.status)}</td></tr>` +
      layerList.map((l) => `<tr class="layer-count"><td>${esc(l.name)}</td><td>${layerItems(l).size}</td></tr>`).join("") +
      `<tr class="layer-count"><td>frontiers</td><td>${c.frontiers.length / 2}</td></tr>` +
      `</table><div class="dim">${esc(c.reason)}</div>`;
  }

  // "dropped 3: no route 2 · visited 1", by the part of each note before its colon.
  function droppedSummary(c) {
    const dropped = c.dropped || [];
    if (dropped.length === 0) return "";
    const by = new Map();
    for (const d of dropped) {
      const why = (d.note || "?").split(":")[0];
      by.set(why, (by.get(why) || 0) + 1);
    }
    const parts = [...by].map(([why, n]) => `${esc(why)} ${n}`).join(" · ");
    return `<div class="dim dropped">dropped ${dropped.length}: ${parts}</div>`;
  }

  function renderTarget(c) {
    const rows = (c.chosen ? [c.chosen] : []).map((t) => [t, true]).concat(c.runners_up.map((t) => [t, false]));
    if (rows.length === 0) {
      $("target").innerHTML = `<div class="dim">no candidate this cycle</div>` + droppedSummary(c);
      return;
    }
    // One column per term name any row carries, in the order they first appear.
    const names = [];
    for (const [t] of rows) for (const name of Object.keys(t.terms)) if (!names.includes(name)) names.push(name);
    // C before the terms, so that it stays in view when many terms make the table wide.
    let html = `<table><tr><th>#</th><th>id</th><th>C</th>${names.map((n) => `<th>${esc(n)}</th>`).join("")}</tr>`;
    rows.forEach(([t, chosen], k) => {
      const cells = names.map((n) => `<td>${n in t.terms ? termValue(t, n) : ""}</td>`).join("");
      html += `<tr class="${chosen ? "chosen" : ""}"${t.note ? ` title="${esc(t.note)}"` : ""}><td>${k + (c.chosen ? 1 : 2)}</td><td>${t.id}</td>` +
              `<td>${f3(t.total)}</td>${cells}</tr>`;
    });
    $("target").innerHTML = html + `</table>` + droppedSummary(c);
  }

  function renderStages(c) {
    const entries = Object.entries(c.stages || {});
    let html = `<table><tr><td>plan() total</td><td>${c.plan_ms.toFixed(2)} ms</td><td></td></tr>`;
    const max = Math.max(1e-9, ...entries.map(([, v]) => v));
    for (const [name, ms] of entries) {
      html += `<tr><td>${esc(name)}</td><td>${ms.toFixed(2)}</td><td style="width:45%"><span class="bar" style="width:${(100 * ms / max).toFixed(1)}%"></span></td></tr>`;
    }
    if (entries.length === 0) html += `<tr><td colspan="3" class="dim">this planner reports no stage times</td></tr>`;
    $("stages").innerHTML = html + "</table>";
  }

  function drawCoverage() {
    const cv = $("coverage"), g = cv.getContext("2d");
    const W = cv.width, H = cv.height, L = 30, B = 18, T = 6, R = 6;
    g.fillStyle = "#1b1d22";
    g.fillRect(0, 0, W, H);
    const curve = model.end.coverage_curve && model.end.coverage_curve.length
      ? model.end.coverage_curve
      : model.cycles.flatMap((c) => [c.t, c.coverage]);
    const tmax = Math.max(model.header.time_limit_s || 0, endTime(), 1);
    const X = (t) => L + (W - L - R) * (t / tmax), Y = (v) => H - B - (H - B - T) * v;
    g.strokeStyle = "#555";
    g.fillStyle = "#999";
    g.font = "10px sans-serif";
    g.beginPath();
    g.moveTo(L, T); g.lineTo(L, H - B); g.lineTo(W - R, H - B);
    g.stroke();
    g.fillText("100%", 2, T + 8);
    g.fillText("0", L - 10, H - B);
    g.fillText(`${tmax.toFixed(0)} s`, W - R - 34, H - 4);
    if (model.header.coverage_target) {
      g.setLineDash([3, 3]);
      g.beginPath();
      g.moveTo(L, Y(model.header.coverage_target)); g.lineTo(W - R, Y(model.header.coverage_target));
      g.stroke();
      g.setLineDash([]);
    }
    g.strokeStyle = "#5fa8ff";
    g.lineWidth = 1.5;
    g.beginPath();
    for (let k = 0; k + 1 < curve.length; k += 2) {
      if (k === 0) g.moveTo(X(curve[k]), Y(curve[k + 1]));
      else g.lineTo(X(curve[k]), Y(curve[k + 1]));
    }
    g.stroke();
    g.strokeStyle = "#ffd54a";
    g.lineWidth = 1;
    g.beginPath();
    g.moveTo(X(clock), T); g.lineTo(X(clock), H - B);
    g.stroke();
  }

  // Read-only state for scripted tests.
  hook.cycle = () => (model ? model.cur : -1);
  hook.cycles = () => (model ? model.cycles.length : 0);
  hook.marker = () => markerScreen;
  hook.clock = () => clock;
  hook.current = () => (model ? current() : null);
  hook.state = () => model;
  hook.toScreen = (x, y) => [sx(x), sy(y)];  // world [m] -> CSS px in the map canvas
  hook.load = (text, name) => load(text, name);  // a replay from a string, as the file picker does
})();
