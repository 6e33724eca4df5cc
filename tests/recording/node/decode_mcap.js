#!/usr/bin/env node
// Decodes every message of an MCAP file with Foxglove's own libraries
// (@mcap/core's indexed and streaming readers, @foxglove/omgidl-parser on the
// schema text, @foxglove/omgidl-serialization on the CDR payload), never with
// mapunc code, and checks what each mapunc type promises (finite vertices,
// probabilities summing to 1, six modes per agent, ...).
//
//   node decode_mcap.js FILE.mcap [--modes N] [--dump] [--no-checks]
//
// Prints a JSON summary per topic on stdout (count, header stamps and a few
// per-type totals the caller compares with its own reading); with --dump,
// also every decoded message (byte arrays as {length, sum}); --no-checks
// decodes without the value checks (for samples made up to test bounds).
// Exit status 1 with the reasons on stderr when anything fails to decode or
// to check.
"use strict";

const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");
const checks = require("./mapunc_checks");

function usage() {
  console.error("usage: node decode_mcap.js FILE.mcap [--modes N] [--dump] [--no-checks]");
  process.exit(2);
}

const args = process.argv.slice(2);
if (args.length < 1) usage();
const file = args[0];
let modes = 6;
let dump = false;
let valueChecks = true;
for (let i = 1; i < args.length; ++i) {
  if (args[i] === "--modes") modes = Number(args[++i]);
  else if (args[i] === "--dump") dump = true;
  else if (args[i] === "--no-checks") valueChecks = false;
  else usage();
}

const failures = [];
function fail(msg) {
  if (failures.length < 50) failures.push(msg);
}

// A readable over the whole file in memory (recordings here are small).
function readable(bytes) {
  return {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
}

function makeDecoders(schemasById, channelsById) {
  const decoders = new Map();
  for (const [id, channel] of channelsById) {
    const schema = schemasById.get(channel.schemaId);
    if (!schema) {
      fail(`channel ${channel.topic}: no schema ${channel.schemaId}`);
      continue;
    }
    if (schema.encoding !== "omgidl") fail(`${channel.topic}: schema encoding ${schema.encoding}`);
    if (channel.messageEncoding !== "cdr")
      fail(`${channel.topic}: message encoding ${channel.messageEncoding}`);
    try {
      const text = new TextDecoder().decode(schema.data);
      decoders.set(id, new MessageReader(schema.name, parseIDL(text)));
    } catch (e) {
      fail(`${channel.topic}: schema ${schema.name} does not parse: ${e.message}`);
    }
  }
  return decoders;
}

async function main() {
  const bytes = new Uint8Array(fs.readFileSync(file));

  // 1. The indexed reader, as Foxglove opens a file: footer, summary, chunk indexes.
  const reader = await McapIndexedReader.Initialize({ readable: readable(bytes) });
  const decoders = makeDecoders(reader.schemasById, reader.channelsById);
  const topics = new Map();
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    topics.set(id, {
      topic: channel.topic,
      type: schema ? schema.name : "",
      metadata: Object.fromEntries(channel.metadata),
      count: 0,
      stamps: [],
      totals: {},
      messages: [],
    });
  }
  let lastLogTime = -1n;
  for await (const msg of reader.readMessages()) {
    const t = topics.get(msg.channelId);
    const decoder = decoders.get(msg.channelId);
    if (!t || !decoder) {
      fail(`message on unknown channel ${msg.channelId}`);
      continue;
    }
    if (msg.logTime < lastLogTime) fail(`${t.topic}: log times out of order`);
    lastLogTime = msg.logTime;
    let decoded;
    try {
      decoded = decoder.readMessage(msg.data);
    } catch (e) {
      fail(`${t.topic} #${t.count}: does not decode: ${e.message}`);
      continue;
    }
    ++t.count;
    const problems = checks.check(t.type, decoded, { modes, totals: t.totals });
    if (valueChecks) for (const problem of problems) fail(`${t.topic} #${t.count - 1}: ${problem}`);
    if (decoded.header) t.stamps.push(decoded.header.stamp_ns.toString());
    if (dump) t.messages.push(checks.plain(decoded));
  }
  const stats = reader.statistics;
  if (!stats) fail("no statistics record in the summary");

  // 2. The streaming reader (CRCs validated), as tools read a file front to back.
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const streamed = new Map();
  for (let rec; (rec = stream.nextRecord()); ) {
    if (rec.type === "Message") streamed.set(rec.channelId, (streamed.get(rec.channelId) || 0) + 1);
  }
  if (!stream.done()) fail("streaming reader: the file does not end with a valid footer");

  const out = { file, library: reader.header.library, topics: [] };
  for (const [id, t] of topics) {
    if ((streamed.get(id) || 0) !== t.count)
      fail(`${t.topic}: ${t.count} messages indexed, ${streamed.get(id) || 0} streamed`);
    if (stats && Number(stats.channelMessageCounts.get(id) || 0n) !== t.count)
      fail(`${t.topic}: statistics say ${stats.channelMessageCounts.get(id)}, read ${t.count}`);
    const entry = { topic: t.topic, type: t.type, metadata: t.metadata, count: t.count,
                    stamps: t.stamps, totals: t.totals };
    if (dump) entry.messages = t.messages;
    out.topics.push(entry);
  }
  process.stdout.write(JSON.stringify(out, null, 1) + "\n");
  if (failures.length > 0) {
    for (const f of failures) console.error("FAIL " + f);
    process.exit(1);
  }
}

main().catch((e) => {
  console.error("FAIL " + (e && e.stack ? e.stack : e));
  process.exit(1);
});
