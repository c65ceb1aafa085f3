// SPDX-License-Identifier: BSD-3-Clause
// The viewer's replay model (viewer/replay.js) without a browser: named layers of any name are
// rebuilt at every cycle, by stepping and through snapshots; version 2 files become the same
// named layers; other versions are refused. Usage: node replay_model_test.js VIEWER_DIR
"use strict";

const path = require("path");
const { parseReplay } = require(path.resolve(process.argv[2] || path.join(__dirname, "../../viewer"), "replay.js"));

let failed = 0;
function check(cond, what) {
  console.log(`${cond ? "ok" : "FAIL"}: ${what}`);
  if (!cond) failed++;
}

function header(version) {
  return {
    type: "header", format: "gvdtg-replay", version, map: "hand", planner: "test", seed: 1, width: 4, height: 3,
    resolution: 0.5, origin: [0, 0], start: [0.25, 0.25, 0], time_limit_s: 10, coverage_target: 0.95,
    cell_states: ["unknown", "free", "occupied"],
  };
}
function cycle(i, layers) {
  return Object.assign({
    type: "cycle", i, t: i, pose: [0.25, 0.25, 0], coverage: 0.1, plan_ms: 1, stages: {}, status: "goal",
    reason: "", map: i === 0 ? [0, 2, 1] : [], frontiers: [], blacklisted: [], goal: [1, 1], path: [], runners_up: [],
  }, layers);
}
const END = { type: "end", end_reason: "time_limit", success: false, coverage: 0.1, exploration_time_s: 2, distance_m: 0, coverage_curve: [], trajectory: [] };
const text = (lines) => lines.map((l) => JSON.stringify(l)).join("\n") + "\n";
const ids = (layer) => [...layer.keys()].sort((a, b) => a - b).join(",");

// Current version: a known and an unknown name of each kind; "rooms" first appears in cycle 1
// and is emptied in cycle 2, "walls" appears in cycle 2.
const v3 = [
  header(3),
  cycle(0, { circles: { gvd_nodes: { add: [[1, 0.5, 0.5, 0.3], [2, 1.0, 0.5, 0.2]], del: [] } },
             polylines: { edges: { add: [[0, 0.5, 0.5, 1.0, 0.5]], del: [] } } }),
  cycle(1, { circles: { rooms: { add: [[7, 1.0, 1.0, 0.0], [8, 1.5, 1.0, 0.4]], del: [] }, gvd_nodes: { add: [], del: [1] } } }),
  cycle(2, { circles: { rooms: { add: [], del: [7, 8] } },
             polylines: { walls: { add: [[0, 0.0, 0.0, 2.0, 0.0, 2.0, 1.5]], del: [] } } }),
];
for (let k = 0; k < 30; ++k) v3.push(cycle(3 + k, {}));  // enough cycles for more than one snapshot
v3.push(END);
const m = parseReplay(text(v3));
check(m.circleNames.join() === "gvd_nodes,rooms", `circle layer names in order of appearance: ${m.circleNames}`);
check(m.polylineNames.join() === "edges,walls", `polyline layer names in order of appearance: ${m.polylineNames}`);
const expect = [
  { gvd_nodes: "1,2", rooms: "", edges: "0", walls: "" },
  { gvd_nodes: "2", rooms: "7,8", edges: "0", walls: "" },
  { gvd_nodes: "2", rooms: "", edges: "0", walls: "0" },
];
const state = () => ({
  gvd_nodes: ids(m.circleLayer("gvd_nodes")), rooms: ids(m.circleLayer("rooms")),
  edges: ids(m.polylineLayer("edges")), walls: ids(m.polylineLayer("walls")),
});
for (const k of [0, 1, 2, 32, 1, 0, 2]) {
  m.seek(k);
  const want = expect[Math.min(k, 2)], got = state();
  check(JSON.stringify(got) === JSON.stringify(want), `cycle ${k}: layers ${JSON.stringify(got)}`);
}
m.seek(1);
check(JSON.stringify(m.circleLayer("rooms").get(8)) === "[8,1.5,1,0.4]", "a circle keeps its id, centre and radius");
m.seek(2);
check(JSON.stringify(m.polylineLayer("walls").get(0)) === "[0,0,2,0,2,1.5]", "a polyline keeps its points");
check(m.circleLayer("no_such_layer").size === 0, "an absent layer is empty");

// Version 2: the fixed gvd, topo and edges keys are the layers gvd_nodes, topo_nodes and edges.
const v2 = [
  header(2),
  cycle(0, { gvd: { add: [[1, 0.5, 0.5, 0.3]], del: [] }, topo: { add: [[4, 1.0, 1.0]], del: [] },
             edges: { add: [[0, 0.5, 0.5, 1.0, 1.0]], del: [] } }),
  cycle(1, { topo: { add: [], del: [4] } }),
  END,
];
const old = parseReplay(text(v2));
check(old.circleNames.join() === "gvd_nodes,topo_nodes" && old.polylineNames.join() === "edges",
      `version 2 layers are named: ${old.circleNames} / ${old.polylineNames}`);
old.seek(0);
check(JSON.stringify(old.circleLayer("topo_nodes").get(4)) === "[4,1,1,0]", "a version 2 topological node has radius 0");
check(old.circleLayer("gvd_nodes").size === 1 && old.polylineLayer("edges").size === 1, "version 2 GVD nodes and edges");
old.seek(1);
check(old.circleLayer("topo_nodes").size === 0, "version 2 deletions apply");

let error = "";
try {
  parseReplay(text([header(1), END]));
} catch (e) {
  error = e.message;
}
check(error.includes("version 1 is not supported"), `another version is refused: ${error}`);

console.log(failed ? `${failed} check(s) failed` : "PASS");
process.exit(failed ? 1 : 0);
