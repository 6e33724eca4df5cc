#!/usr/bin/env node
// A Foxglove WebSocket client built on Foxglove's own @foxglove/ws-protocol
// (FoxgloveClient over the `ws` package): connects to `mapunc view`, checks
// serverInfo and the advertised channels, subscribes to every channel,
// decodes what arrives — cdr channels with @foxglove/omgidl-parser and
// @foxglove/omgidl-serialization on the advertised schema, the
// foxglove.SceneUpdate channel as JSON — and checks the values
// (mapunc_checks.js; scene entities with lines and ellipses).
//
//   node ws_client.js ws://127.0.0.1:PORT --need TOPIC:N[,TOPIC:N...] [--timeout-s S] [--modes N]
//
// Waits until every TOPIC of --need has delivered N messages (or the timeout),
// prints a JSON summary per channel and exits 0, or 1 with the reasons.
"use strict";

const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");
const checks = require("./mapunc_checks");

const args = process.argv.slice(2);
const url = args[0];
let need = new Map();
let timeoutS = 60;
let modes = 6;
for (let i = 1; i < args.length; ++i) {
  if (args[i] === "--need")
    for (const item of args[++i].split(",")) {
      const [topic, n] = item.split(":");
      need.set(topic, Number(n));
    }
  else if (args[i] === "--timeout-s") timeoutS = Number(args[++i]);
  else if (args[i] === "--modes") modes = Number(args[++i]);
}
if (!url || need.size === 0) {
  console.error("usage: node ws_client.js URL --need TOPIC:N[,...] [--timeout-s S] [--modes N]");
  process.exit(2);
}

const failures = [];
const fail = (m) => failures.length < 50 && failures.push(m);
const channels = new Map(); // channel id -> {channel, decode, topic, count, totals}
const bySub = new Map(); // subscription id -> channel id
let serverInfo;

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });

function finish() {
  const out = { serverInfo, channels: [] };
  for (const [id, c] of channels)
    out.channels.push({ id, topic: c.topic, encoding: c.channel.encoding,
                        schemaName: c.channel.schemaName, schemaEncoding: c.channel.schemaEncoding,
                        count: c.count, totals: c.totals });
  for (const [topic, n] of need) {
    const c = [...channels.values()].find((x) => x.topic === topic);
    if (!c) fail(`channel ${topic} was not advertised`);
    else if (c.count < n) fail(`${topic}: ${c.count} messages, needed ${n}`);
  }
  process.stdout.write(JSON.stringify(out, null, 1) + "\n");
  for (const f of failures) console.error("FAIL " + f);
  client.close();
  process.exit(failures.length > 0 ? 1 : 0);
}

function done() {
  for (const [topic, n] of need) {
    const c = [...channels.values()].find((x) => x.topic === topic);
    if (!c || c.count < n) return false;
  }
  return true;
}

function checkScene(m, totals) {
  const problems = [];
  if (!Array.isArray(m.entities) || m.entities.length === 0) return ["no entities"];
  for (const e of m.entities) {
    if (e.frame_id !== "global") problems.push(`entity ${e.id}: frame ${e.frame_id}`);
    if (!e.timestamp || typeof e.timestamp.sec !== "number") problems.push(`entity ${e.id}: no timestamp`);
    totals[e.id + "_updates"] = (totals[e.id + "_updates"] || 0) + 1;
    totals[e.id + "_lines"] = (totals[e.id + "_lines"] || 0) + e.lines.length;
    totals[e.id + "_ellipses"] = (totals[e.id + "_ellipses"] || 0) + e.spheres.length;
    for (const l of e.lines)
      for (const p of l.points)
        if (![p.x, p.y, p.z].every(Number.isFinite)) problems.push(`entity ${e.id}: non-finite point`);
    for (const s of e.spheres)
      if (!(s.size.x > 0 && s.size.y > 0)) problems.push(`entity ${e.id}: an ellipse without size`);
  }
  return problems;
}

client.on("error", (e) => {
  fail("client error: " + (e && e.message ? e.message : e));
  finish();
});
client.on("close", () => {
  if (!done()) fail("connection closed early");
  finish();
});
client.on("serverInfo", (info) => {
  serverInfo = info;
});
client.on("advertise", (list) => {
  for (const ch of list) {
    const c = { channel: ch, topic: ch.topic, count: 0, totals: {}, decode: undefined };
    try {
      if (ch.encoding === "cdr") {
        if (ch.schemaEncoding !== "omgidl") fail(`${ch.topic}: schema encoding ${ch.schemaEncoding}`);
        const reader = new MessageReader(ch.schemaName, parseIDL(ch.schema));
        c.decode = (bytes) => reader.readMessage(bytes);
      } else if (ch.encoding === "json") {
        JSON.parse(ch.schema); // the JSON Schema must at least be JSON
        c.decode = (bytes) => JSON.parse(new TextDecoder().decode(bytes));
      } else {
        fail(`${ch.topic}: encoding ${ch.encoding}`);
      }
    } catch (e) {
      fail(`${ch.topic}: schema does not parse: ${e.message}`);
    }
    channels.set(ch.id, c);
    bySub.set(client.subscribe(ch.id), ch.id);
  }
});
client.on("message", ({ subscriptionId, data }) => {
  const c = channels.get(bySub.get(subscriptionId));
  if (!c) return fail(`message for unknown subscription ${subscriptionId}`);
  if (!c.decode) return;
  let m;
  try {
    m = c.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  } catch (e) {
    return fail(`${c.topic} #${c.count}: does not decode: ${e.message}`);
  }
  ++c.count;
  const problems = c.channel.encoding === "json" ? checkScene(m, c.totals)
                                                  : checks.check(c.channel.schemaName, m, { modes, totals: c.totals });
  for (const p of problems) fail(`${c.topic} #${c.count - 1}: ${p}`);
  if (done()) finish();
});
setTimeout(() => {
  fail(`timeout after ${timeoutS} s`);
  finish();
}, timeoutS * 1000);
