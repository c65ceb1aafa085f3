// SPDX-License-Identifier: BSD-3-Clause
// The replay model of the gvdtg viewer: parses a replay (docs/replay.md) and rebuilds the map and
// the planner's named layers at any cycle by applying deltas from the nearest in-memory snapshot.
// No DOM here: the page (viewer.js) draws what this model holds.
"use strict";

// Cell states as in the file ("cell_states").
const CELL_UNKNOWN = 0, CELL_FREE = 1, CELL_OCCUPIED = 2;
const REPLAY_VERSION = 3, REPLAY_VERSION_COMPAT = 2;
const NO_LAYER = new Map();  // what a layer lookup of an absent name returns (never written)

// A version 2 cycle held three fixed layers; they are the gvdtg planner's layers of those names,
// so the rest of the viewer sees only named layers.
function fromVersion2(c) {
  const out = Object.assign({}, c, { circles: {}, polylines: {} });
  delete out.gvd;
  delete out.topo;
  delete out.edges;
  if (c.gvd) out.circles.gvd_nodes = c.gvd;
  if (c.topo) out.circles.topo_nodes = { add: c.topo.add.map((e) => [e[0], e[1], e[2], 0]), del: c.topo.del };
  if (c.edges) out.polylines.edges = c.edges;
  return out;
}

function parseReplay(text) {
  const lines = text.split("\n");
  let header = null, end = null;
  const cycles = [];
  for (let n = 0; n < lines.length; ++n) {
    const line = lines[n];
    if (!line.trim()) continue;
    let j;
    try {
      j = JSON.parse(line);
    } catch (e) {
      throw new Error(`line ${n + 1}: not JSON (${e.message})`);
    }
    if (!header) {
      if (j.type !== "header" || j.format !== "gvdtg-replay") throw new Error("line 1 is not a gvdtg-replay header");
      if (j.version !== REPLAY_VERSION && j.version !== REPLAY_VERSION_COMPAT)
        throw new Error(`replay version ${j.version} is not supported (this viewer reads ${REPLAY_VERSION_COMPAT} and ${REPLAY_VERSION})`);
      header = j;
    } else if (j.type === "cycle") {
      cycles.push(header.version === REPLAY_VERSION_COMPAT ? fromVersion2(j) : j);
    } else if (j.type === "end") {
      end = j;
    } else {
      throw new Error(`line ${n + 1}: unknown line type '${j.type}'`);
    }
  }
  if (!header) throw new Error("empty replay: no header line");
  if (!end) end = { end_reason: "(truncated)", trajectory: [], coverage_curve: [] };
  return new ReplayModel(header, cycles, end);
}

class ReplayModel {
  constructor(header, cycles, end) {
    this.header = header;
    this.cycles = cycles;
    this.end = end;
    this.width = header.width;
    this.height = header.height;
    this.resolution = header.resolution;
    this.origin = { x: header.origin[0], y: header.origin[1] };
    const cells = this.width * this.height;
    // Snapshots: at most ~256 MB of map copies, at least every 64 cycles... or fewer when the
    // map is small (then more snapshots cost nothing).
    const maxSnapshots = Math.max(2, Math.floor(256e6 / cells));
    this.snapshotEvery = Math.max(8, Math.ceil(cycles.length / maxSnapshots));
    this.map = new Uint8Array(cells);
    this.circles = new Map();    // layer name -> Map(id -> [id, x, y, r])
    this.polylines = new Map();  // layer name -> Map(id -> flat [x0, y0, x1, y1, ...])
    // Every layer name of the file, in the order it first appears (for toggles and the panel).
    this.circleNames = [];
    this.polylineNames = [];
    this.cur = -1;           // cycle the state holds (-1: before the first)
    this.snapshots = [];     // {cycle, map, circles, polylines}
    // Trajectory (flat [t, x, y, yaw, ...]) and the cycles' times, for time lookups.
    this.traj = end.trajectory || [];
    this.times = cycles.map((c) => c.t);
    // Build the snapshots in one pass (also validates the runs).
    for (let k = 0; k < cycles.length; ++k) {
      for (const name of Object.keys(cycles[k].circles || {})) if (!this.circleNames.includes(name)) this.circleNames.push(name);
      for (const name of Object.keys(cycles[k].polylines || {})) if (!this.polylineNames.includes(name)) this.polylineNames.push(name);
      this.applyCycle(cycles[k], null);
      this.cur = k;
      if (k % this.snapshotEvery === 0) this.snapshots.push(this.snapshot());
    }
    this.dirty = null;
  }

  snapshot() {
    return { cycle: this.cur, map: this.map.slice(), circles: copyLayers(this.circles), polylines: copyLayers(this.polylines) };
  }

  // The circle layer `name` (id -> [id, x, y, r]), empty when the state has none of that name.
  circleLayer(name) { return this.circles.get(name) || NO_LAYER; }
  // The polyline layer `name` (id -> flat [x0, y0, ...]), empty when there is none.
  polylineLayer(name) { return this.polylines.get(name) || NO_LAYER; }

  // Applies one cycle's deltas. `dirty` (or null) collects the changed cell box {x0, y0, x1, y1}.
  applyCycle(c, dirty) {
    const runs = c.map || [];
    const map = this.map, w = this.width, cells = map.length;
    let end = 0;
    for (let k = 0; k + 2 < runs.length; k += 3) {
      const index = end + runs[k], len = runs[k + 1], state = runs[k + 2];
      if (index + len > cells) throw new Error(`cycle ${c.i}: a map run leaves the grid`);
      map.fill(state, index, index + len);
      end = index + len;
      if (dirty) {
        const y0 = Math.floor(index / w), y1 = Math.floor((index + len - 1) / w);
        const x0 = y0 === y1 ? index % w : 0, x1 = y0 === y1 ? (index + len - 1) % w : w - 1;
        if (x0 < dirty.x0) dirty.x0 = x0;
        if (x1 > dirty.x1) dirty.x1 = x1;
        if (y0 < dirty.y0) dirty.y0 = y0;
        if (y1 > dirty.y1) dirty.y1 = y1;
      }
    }
    // {name: {add, del}}: ids deleted first, then entries added (a moved one is both).
    const apply = (deltas, layers, value) => {
      for (const [name, d] of Object.entries(deltas || {})) {
        let layer = layers.get(name);
        if (!layer) layers.set(name, (layer = new Map()));
        for (const id of d.del) layer.delete(id);
        for (const e of d.add) layer.set(e[0], value(e));
      }
    };
    apply(c.circles, this.circles, (e) => e);
    apply(c.polylines, this.polylines, (e) => e.slice(1));
  }

  // Moves the state to cycle k. Returns {full: true} when the whole map must be redrawn, else
  // {full: false, box} with the changed cell box (box null when no cell changed).
  seek(k) {
    k = Math.max(0, Math.min(this.cycles.length - 1, k));
    if (k === this.cur) return { full: false, box: null };
    if (k > this.cur && k - this.cur <= this.snapshotEvery) {
      const box = { x0: Infinity, y0: Infinity, x1: -1, y1: -1 };
      for (let i = this.cur + 1; i <= k; ++i) this.applyCycle(this.cycles[i], box);
      this.cur = k;
      return { full: false, box: box.x1 >= 0 ? box : null };
    }
    let s = this.snapshots[0];
    for (const snap of this.snapshots) if (snap.cycle <= k) s = snap;
    this.map.set(s.map);
    this.circles = copyLayers(s.circles);
    this.polylines = copyLayers(s.polylines);
    for (let i = s.cycle + 1; i <= k; ++i) this.applyCycle(this.cycles[i], null);
    this.cur = k;
    return { full: true, box: null };
  }

  // Index of the last trajectory sample with t <= time (-1 when none).
  trajIndexAt(time) {
    const n = this.traj.length / 4;
    let lo = 0, hi = n - 1, best = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (this.traj[4 * mid] <= time + 1e-9) {
        best = mid;
        lo = mid + 1;
      } else {
        hi = mid - 1;
      }
    }
    return best;
  }

  // Robot pose at `time` from the trajectory (the cycle's pose when there is none).
  poseAt(time, cycle) {
    const i = this.trajIndexAt(time);
    if (i < 0) return { x: cycle.pose[0], y: cycle.pose[1], yaw: cycle.pose[2] };
    return { x: this.traj[4 * i + 1], y: this.traj[4 * i + 2], yaw: this.traj[4 * i + 3] };
  }

  // Last cycle whose time is <= time.
  cycleAt(time) {
    let lo = 0, hi = this.times.length - 1, best = 0;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (this.times[mid] <= time + 1e-9) {
        best = mid;
        lo = mid + 1;
      } else {
        hi = mid - 1;
      }
    }
    return best;
  }
}

// A copy of layers (name -> Map(id -> entry)) whose Maps can change without touching the original.
function copyLayers(layers) {
  return new Map([...layers].map(([name, items]) => [name, new Map(items)]));
}

if (typeof module !== "undefined") module.exports = { parseReplay, ReplayModel, CELL_UNKNOWN, CELL_FREE, CELL_OCCUPIED };
