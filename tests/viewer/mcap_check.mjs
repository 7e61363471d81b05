// Reads an MCAP file back with the official reader (@mcap/core) twice, as a stream (every
// record, CRCs validated) and through the summary (indexed reads by chunk), and checks
// channels, message counts and the time range against expectations:
//
//   node mcap_check.mjs FILE [--topic NAME=COUNT]... [--start SECONDS] [--end SECONDS]
//                            [--scene-schema] [--json] [--scene-json FILE]
//
// --scene-json: a lab scene: /mrnav/scene/static has 1 message, /mrnav/scene one per frame of
// the scene_<r>.json written with it, from t = 0 to its last frame (implies --scene-schema).
// --topic: the channel exists with exactly COUNT messages (COUNT "+" = at least one);
// --start/--end: the first/last log time (1 us tolerance); --scene-schema: every channel whose
// topic starts with /mrnav/scene has schema foxglove.SceneUpdate (jsonschema, json) and every
// message parses as a SceneUpdate object; --json: every message with message encoding json
// parses. Prints one JSON line with what was read; exits 1 on the first failed check.
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const viewerRoot = process.env.MRNAV_VIEWER_DIR ?? join(here, "../../tools/viewer");
const require = createRequire(join(viewerRoot, "package.json"));
const { McapIndexedReader, McapStreamReader } = await import(require.resolve("@mcap/core"));

function fail(message) {
  console.error(`mcap_check: ${message}`);
  process.exit(1);
}

const args = process.argv.slice(2);
if (args.length === 0) fail("usage: mcap_check.mjs FILE [--topic NAME=COUNT]... [--start S] [--end S]");
const file = args[0];
const topics = new Map();
let start;
let end;
let sceneSchema = false;
let parseJson = false;
for (let i = 1; i < args.length; ++i) {
  const a = args[i];
  if (a === "--topic") {
    const [name, count] = args[++i].split("=");
    topics.set(name, count);
  } else if (a === "--start") start = Number(args[++i]);
  else if (a === "--end") end = Number(args[++i]);
  else if (a === "--scene-schema") sceneSchema = true;
  else if (a === "--json") parseJson = true;
  else if (a === "--scene-json") {
    const frames = JSON.parse(readFileSync(args[++i], "utf8")).frames.t;
    topics.set("/mrnav/scene/static", "1");
    topics.set("/mrnav/scene", String(frames.length));
    start = 0;
    end = frames[frames.length - 1];
    sceneSchema = true;
  }
  else fail(`unknown argument ${a}`);
}

const bytes = new Uint8Array(readFileSync(file));

// 1. Stream every record (validates chunk CRCs and record framing through the footer).
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const streamCounts = new Map();
const channelsById = new Map();
const schemasById = new Map();
let streamMessages = 0;
let sawFooter = false;
let statistics;
for (let record; (record = stream.nextRecord()); ) {
  switch (record.type) {
    case "Schema": schemasById.set(record.id, record); break;
    case "Channel": channelsById.set(record.id, record); break;
    case "Message": {
      ++streamMessages;
      const topic = channelsById.get(record.channelId)?.topic;
      if (topic === undefined) fail(`message on unknown channel ${record.channelId}`);
      streamCounts.set(topic, (streamCounts.get(topic) ?? 0) + 1);
      break;
    }
    case "Statistics": statistics = record; break;
    case "Footer": sawFooter = true; break;
    default: break;
  }
}
if (!stream.done()) fail("stream reader did not reach the end magic");
if (!sawFooter) fail("no footer");

// 2. Indexed: summary (schemas, channels, statistics, chunk indexes) and all messages by chunk.
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const reader = await McapIndexedReader.Initialize({ readable });
if (reader.chunkIndexes.length === 0 && streamMessages > 0) fail("no chunk indexes in the summary");
const stats = reader.statistics ?? statistics;
if (!stats) fail("no Statistics record");
const byTopic = new Map();
for (const ch of reader.channelsById.values()) byTopic.set(ch.topic, ch);
const counts = new Map();  // per topic (a topic may have several channels)
const channelCounts = new Map();
let minTime;
let maxTime;
let previous = -1n;
let indexed = 0;
for await (const m of reader.readMessages()) {
  ++indexed;
  if (m.logTime < previous) fail("indexed messages are not in log-time order");
  previous = m.logTime;
  minTime = minTime === undefined || m.logTime < minTime ? m.logTime : minTime;
  maxTime = maxTime === undefined || m.logTime > maxTime ? m.logTime : maxTime;
  const ch = reader.channelsById.get(m.channelId);
  counts.set(ch.topic, (counts.get(ch.topic) ?? 0) + 1);
  channelCounts.set(m.channelId, (channelCounts.get(m.channelId) ?? 0) + 1);
  const schema = reader.schemasById.get(ch.schemaId);
  const isScene = ch.topic.startsWith("/mrnav/scene");
  if ((parseJson && ch.messageEncoding === "json") || (sceneSchema && isScene)) {
    let value;
    try {
      value = JSON.parse(new TextDecoder().decode(m.data));
    } catch (e) {
      fail(`${ch.topic}: message at ${m.logTime} is not JSON: ${e.message}`);
    }
    if (sceneSchema && isScene) {
      if (schema?.name !== "foxglove.SceneUpdate" || schema.encoding !== "jsonschema" || ch.messageEncoding !== "json") {
        fail(`${ch.topic}: schema ${schema?.name}/${schema?.encoding}, encoding ${ch.messageEncoding}`);
      }
      if (!Array.isArray(value.entities) || !Array.isArray(value.deletions)) fail(`${ch.topic}: not a SceneUpdate`);
      for (const e of value.entities) {
        if (typeof e.id !== "string" || typeof e.frame_id !== "string" || typeof e.timestamp?.sec !== "number") {
          fail(`${ch.topic}: entity without id/frame_id/timestamp`);
        }
      }
    }
  }
}
if (indexed !== streamMessages) fail(`indexed reader read ${indexed} messages, stream reader ${streamMessages}`);
if (BigInt(indexed) !== stats.messageCount) fail(`statistics say ${stats.messageCount} messages, read ${indexed}`);
for (const [id, n] of stats.channelMessageCounts) {
  const topic = reader.channelsById.get(id)?.topic;
  const read = channelCounts.get(id) ?? 0;
  if (read !== Number(n)) fail(`statistics: channel ${id} (${topic}) ${n} messages, read ${read}`);
}
for (const [topic, n] of streamCounts) {
  if (counts.get(topic) !== n) fail(`${topic}: stream ${n}, indexed ${counts.get(topic)}`);
}
if (indexed > 0 && (stats.messageStartTime !== minTime || stats.messageEndTime !== maxTime)) {
  fail(`statistics time range ${stats.messageStartTime}..${stats.messageEndTime}, messages ${minTime}..${maxTime}`);
}
for (const [topic, expected] of topics) {
  if (!byTopic.has(topic)) fail(`no channel ${topic} (channels: ${[...byTopic.keys()].join(", ")})`);
  const n = counts.get(topic) ?? 0;
  if (expected === "+" ? n < 1 : n !== Number(expected)) fail(`${topic}: ${n} messages, expected ${expected}`);
}
const seconds = (t) => Number(t) / 1e9;
if (start !== undefined && Math.abs(seconds(minTime) - start) > 1e-6) fail(`first message at ${seconds(minTime)} s, expected ${start}`);
if (end !== undefined && Math.abs(seconds(maxTime) - end) > 1e-6) fail(`last message at ${seconds(maxTime)} s, expected ${end}`);
console.log(JSON.stringify({
  file, bytes: bytes.byteLength, messages: indexed, chunks: reader.chunkIndexes.length,
  start_s: minTime === undefined ? null : seconds(minTime), end_s: maxTime === undefined ? null : seconds(maxTime),
  channels: Object.fromEntries([...byTopic.keys()].map((t) => [t, counts.get(t) ?? 0])),
}));
