// What each mapunc message type promises (idl/README.md), checked on a
// message decoded by Foxglove's libraries; shared by the MCAP and the
// WebSocket tests. check() returns a list of problems (empty: fine) and adds
// per-type totals into opts.totals.
"use strict";

function finite(x) {
  return typeof x === "number" && Number.isFinite(x);
}

function add(totals, key, n) {
  totals[key] = (totals[key] || 0) + n;
}

function checkHeader(h, frame, problems) {
  if (!h) return problems.push("no header");
  if (typeof h.stamp_ns !== "bigint") problems.push("header.stamp_ns is not an int64");
  if (frame !== undefined && h.frame_id !== frame)
    problems.push(`header.frame_id '${h.frame_id}', expected '${frame}'`);
}

function near(a, b, tol) {
  return Math.abs(a - b) <= tol;
}

const byType = {
  "mapunc::msg::ProbVectorMap"(m, opts, p) {
    checkHeader(m.header, "ego", p);
    if (m.class_names.length === 0) p.push("no class_names");
    add(opts.totals, "elements", m.elements.length);
    for (const [i, e] of m.elements.entries()) {
      if (e.vertices.length === 0) p.push(`element ${i}: no vertices`);
      add(opts.totals, "vertices", e.vertices.length);
      for (const v of e.vertices) {
        if (![v.x_m, v.y_m, v.b_x_m, v.b_y_m].every(finite)) p.push(`element ${i}: non-finite vertex`);
        if (!(v.b_x_m >= 0 && v.b_y_m >= 0)) p.push(`element ${i}: negative scale`);
      }
      if (e.class_probabilities.length !== m.class_names.length)
        p.push(`element ${i}: ${e.class_probabilities.length} class probabilities`);
      const sum = Array.from(e.class_probabilities).reduce((a, b) => a + b, 0);
      if (!near(sum, 1, 1e-3)) p.push(`element ${i}: class probabilities sum to ${sum}`);
    }
  },
  "mapunc::msg::PredictedTrajectories"(m, opts, p) {
    checkHeader(m.header, "global", p);
    if (m.step_ns !== 100000000n) p.push(`step_ns ${m.step_ns}`);
    add(opts.totals, "agents", m.agents.length);
    for (const a of m.agents) {
      if (a.modes.length !== opts.modes) p.push(`track ${a.track_id}: ${a.modes.length} modes`);
      add(opts.totals, "modes", a.modes.length);
      const sum = a.modes.reduce((s, mode) => s + mode.probability, 0);
      if (!near(sum, 1, 1e-3)) p.push(`track ${a.track_id}: mode probabilities sum to ${sum}`);
      for (const mode of a.modes) {
        if (mode.points.length === 0) p.push(`track ${a.track_id}: a mode without points`);
        add(opts.totals, "points", mode.points.length);
        for (const q of mode.points)
          if (![q.x_m, q.y_m, q.b_x_m, q.b_y_m].every(finite))
            p.push(`track ${a.track_id}: non-finite point`);
      }
    }
  },
  "mapunc::msg::TrackedObjects"(m, opts, p) {
    checkHeader(m.header, "global", p);
    add(opts.totals, "objects", m.objects.length);
    for (const o of m.objects)
      if (![o.position_m.x, o.position_m.y, o.yaw_rad].every(finite))
        p.push(`track ${o.track_id}: non-finite state`);
  },
  "mapunc::msg::EgoState"(m, opts, p) {
    checkHeader(m.header, "global", p);
    const q = m.pose_global.orientation;
    if (!near(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z, 1, 1e-3))
      p.push("orientation is not a unit quaternion");
    if (![m.pose_global.position_m.x, m.velocity_mps.x, m.yaw_rate_rps].every(finite))
      p.push("non-finite state");
  },
  "mapunc::msg::ServiceHealth"(m, opts, p) {
    checkHeader(m.header, "", p);
    if (m.service.length === 0) p.push("no service name");
    if (![0, 1, 2].includes(m.state)) p.push(`state ${m.state}`);
    add(opts.totals, "inputs", m.inputs.length);
  },
  "mapunc::msg::CameraRig"(m, opts, p) {
    checkHeader(m.header, undefined, p);
    add(opts.totals, "cameras", m.cameras.length);
  },
  "mapunc::msg::CameraImage"(m, opts, p) {
    checkHeader(m.header, undefined, p);
    add(opts.totals, "bytes", m.data.length);
  },
};

function check(type, message, opts) {
  const problems = [];
  const f = byType[type];
  if (!f) return [`no checks for type ${type}`];
  f(message, opts, problems);
  return problems;
}

// A decoded message as JSON-safe values: bigints as strings, byte arrays summarised.
function plain(v) {
  if (typeof v === "bigint") return v.toString();
  if (v instanceof Uint8Array) return { length: v.length, sum: v.reduce((a, b) => a + b, 0) };
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") {
    const o = {};
    for (const [k, x] of Object.entries(v)) o[k] = plain(x);
    return o;
  }
  return v;
}

module.exports = { check, plain };
