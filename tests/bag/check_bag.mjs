// Reads a bag recorded by `orchestrator eval --record` with readers nobody in this
// workspace wrote: @mcap/core (the indexed reader, then the stream reader with every CRC
// checked) and @foxglove/rosmsg2-serialization (CDR by the .msg schema each channel
// carries). It decodes every message, checks what the fields must say, recomputes each
// episode's observation hash (FNV-1a 64 over its camera frames' bytes and rewards, the
// hash the policy logged in actions.jsonl from what it received) and prints one JSON
// object. Exit status 1, with the reasons, when anything does not hold.
//
// usage: node check_bag.mjs BAG_DIR [ACTIONS_JSONL]
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const [bagDir, actionsFile] = process.argv.slice(2);
if (!bagDir) {
  console.error("usage: node check_bag.mjs BAG_DIR [ACTIONS_JSONL]");
  process.exit(2);
}
const problems = [];
const fail = (what) => {
  if (problems.length < 50) problems.push(what);
};

const metadata = await readFile(`${bagDir}/metadata.yaml`, "utf8");
const file = `${bagDir}/${/relative_file_paths:\n\s+- (\S+)/.exec(metadata)?.[1]}`;
const handle = await open(file, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, size) => {
    const buffer = new Uint8Array(Number(size));
    await handle.read(buffer, 0, Number(size), Number(offset));
    return buffer;
  },
};
const reader = await McapIndexedReader.Initialize({ readable });
const result = {
  file,
  profile: reader.header.profile,
  library: reader.header.library,
  statistics: {
    messages: Number(reader.statistics?.messageCount ?? -1),
    chunks: reader.statistics?.chunkCount ?? -1,
    channels: reader.statistics?.channelCount ?? -1,
    schemas: reader.statistics?.schemaCount ?? -1,
  },
  topics: {},
  episodes: [],
};

const readers = new Map();
for (const [id, channel] of reader.channelsById) {
  const schema = reader.schemasById.get(channel.schemaId);
  if (schema.encoding !== "ros2msg") fail(`${channel.topic}: schema encoding ${schema.encoding}`);
  if (channel.messageEncoding !== "cdr") fail(`${channel.topic}: message encoding ${channel.messageEncoding}`);
  if (!channel.metadata.get("offered_qos_profiles")?.startsWith("- history:"))
    fail(`${channel.topic}: no offered_qos_profiles`);
  const definition = new TextDecoder().decode(schema.data);
  readers.set(id, new MessageReader(parse(definition, { ros2: true })));
  result.topics[channel.topic] = { type: schema.name, messages: 0 };
}

const stamp = (t) => BigInt(t.sec) * 1000000000n + BigInt(t.nanosec);
const frames = new Map(); // "ns stamp" -> Uint8Array
const rewards = []; // {ns, key, step, reward, stamp}
let count = 0;
for await (const m of reader.readMessages({ validateCrcs: true })) {
  const channel = reader.channelsById.get(m.channelId);
  const schema = reader.schemasById.get(channel.schemaId).name;
  const topic = channel.topic;
  const ns = topic.split("/")[1];
  let msg;
  try {
    msg = readers.get(m.channelId).readMessage(m.data);
  } catch (e) {
    fail(`${topic} #${m.sequence}: does not decode: ${e.message}`);
    continue;
  }
  // A serialized payload is padded to a multiple of 4 bytes (RTPS): up to 3 bytes may
  // follow the message, never more.
  const left = m.data.length - readers.get(m.channelId).lastReadByteLength();
  if (left >= 4 || (left > 0 && m.data.length % 4 !== 0))
    fail(`${topic} #${m.sequence}: ${left} bytes left over after the message`);
  ++count;
  ++result.topics[topic].messages;
  const header = msg.header?.stamp ?? (schema === "rosgraph_msgs/msg/Clock" ? msg.clock : undefined);
  if (header !== undefined && stamp(header) !== m.logTime)
    fail(`${topic} #${m.sequence}: stamp ${stamp(header)} but log time ${m.logTime}`);
  if (schema === "sensor_msgs/msg/Image") {
    if (msg.encoding !== "rgb8" && msg.encoding !== "bgr8") fail(`${topic}: encoding ${msg.encoding}`);
    if (msg.step !== msg.width * 3 || msg.data.length !== msg.step * msg.height)
      fail(`${topic} #${m.sequence}: ${msg.width}x${msg.height} step ${msg.step} with ${msg.data.length} bytes`);
    frames.set(`${ns} ${m.logTime}`, msg.data);
    result.image = { width: msg.width, height: msg.height, encoding: msg.encoding, frame_id: msg.header.frame_id };
  } else if (schema === "follow_msgs/msg/StepReward") {
    const sum = msg.constant_term + msg.distance_term + msg.angle_term;
    if (!(Math.abs(sum - msg.reward) <= 1e-9 * Math.max(1, Math.abs(msg.reward))))
      fail(`${topic} #${m.sequence}: reward ${msg.reward} is not the sum of its terms ${sum}`);
    rewards.push({ ns, key: `${msg.episode}/${msg.attempt}`, step: msg.step, reward: msg.reward, stamp: m.logTime });
  } else if (schema === "geometry_msgs/msg/Twist") {
    for (const v of [msg.linear.x, msg.linear.y, msg.angular.z])
      if (!Number.isFinite(v)) fail(`${topic} #${m.sequence}: command ${v}`);
  } else if (schema === "nav_msgs/msg/Odometry") {
    const q = msg.pose.pose.orientation;
    const norm = Math.hypot(q.x, q.y, q.z, q.w);
    if (Math.abs(norm - 1) > 1e-6) fail(`${topic} #${m.sequence}: orientation of norm ${norm}`);
    if (msg.pose.covariance.length !== 36) fail(`${topic}: covariance of ${msg.pose.covariance.length}`);
  }
}
result.messages = count;
if (count !== result.statistics.messages) fail(`read ${count} messages, the statistics say ${result.statistics.messages}`);

// metadata.yaml's counts are the file's
for (const [, name, n] of metadata.matchAll(/name: (\S+)\n(?:.*\n){3}?.*\n\s+message_count: (\d+)/g))
  if (result.topics[name] && result.topics[name].messages !== Number(n))
    fail(`metadata.yaml: ${name} has ${n} messages, the file ${result.topics[name].messages}`);

// Each episode's observation hash from its frames and rewards, as the policy hashed them.
const episodes = new Map();
for (const r of rewards) {
  const frame = frames.get(`${r.ns} ${r.stamp}`);
  if (!frame) {
    fail(`${r.ns}: reward of episode ${r.key} step ${r.step} has no frame of the same stamp`);
    continue;
  }
  const key = `${r.ns} ${r.key}`;
  if (!episodes.has(key)) episodes.set(key, []);
  episodes.get(key).push({ step: r.step, frame, reward: r.reward });
}
const prime = 1099511628211n, mask = (1n << 64n) - 1n;
for (const [key, steps] of episodes) {
  steps.sort((a, b) => a.step - b.step);
  let h = 14695981039346656037n;
  const bytes = new Uint8Array(8);
  for (const s of steps) {
    for (const b of s.frame) h = ((h ^ BigInt(b)) * prime) & mask;
    new DataView(bytes.buffer).setFloat64(0, s.reward, true);
    for (const b of bytes) h = ((h ^ BigInt(b)) * prime) & mask;
  }
  const [ns, ea] = key.split(" ");
  const [episode, attempt] = ea.split("/").map(Number);
  result.episodes.push({ ns, episode, attempt, steps: steps.length, observation_hash: h.toString(16).padStart(16, "0") });
}
if (actionsFile) {
  const logged = (await readFile(actionsFile, "utf8")).trim().split("\n").map((l) => JSON.parse(l));
  let matched = 0;
  for (const l of logged) {
    const e = result.episodes.find((x) => x.episode === l.episode && x.attempt === l.attempt && x.observation_hash === l.observation_hash);
    if (e && e.steps === l.steps) ++matched;
    else fail(`episode ${l.episode} attempt ${l.attempt}: the bag's frames and rewards do not hash to the logged ${l.observation_hash}`);
  }
  result.episodes_matching_the_policy_log = matched;
}

// The stream reader reads the same file front to back, every CRC checked.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(new Uint8Array(await readFile(file)));
let streamed = 0;
for (let r; (r = stream.nextRecord()); ) if (r.type === "Message") ++streamed;
if (!stream.done()) fail("the stream reader did not reach the end of the file");
if (streamed !== count) fail(`the stream reader read ${streamed} messages, the indexed reader ${count}`);
result.streamed = streamed;

await handle.close();
result.problems = problems;
console.log(JSON.stringify(result, null, 1));
process.exit(problems.length ? 1 : 0);
