// SPDX-License-Identifier: BSD-3-Clause
// Writes the bag fixtures of test/data/bags with implementations that share no code with
// scanfeat's readers: messages serialised by @foxglove/rosmsg-serialization (ROS 1) and
// @foxglove/rosmsg2-serialization (ROS 2 CDR), MCAP files by @mcap/core, the SQLite file by
// sql.js, chunks compressed by compressjs (bz2), lz4js (LZ4 frames) and @foxglove/wasm-zstd.
// The ROS 1 bag records are laid out here from the format's specification
// (http://wiki.ros.org/Bags/Format/2.0). The same scans are written as a range file
// (scans.csv), which the tests read beside each bag.
//
//   cd scripts/bag-fixtures && npm ci && node make_fixtures.mjs ../../test/data/bags
import fs from "node:fs";
import path from "node:path";

import { parse } from "@foxglove/rosmsg";
import { MessageWriter as Ros1Writer } from "@foxglove/rosmsg-serialization";
import { MessageWriter as Ros2Writer } from "@foxglove/rosmsg2-serialization";
import { McapWriter } from "@mcap/core";
import compressjs from "compressjs";
import lz4 from "lz4js";
import initSqlJs from "sql.js";
import * as zstd from "@foxglove/wasm-zstd";

const out = process.argv[2] ?? "../../test/data/bags";
fs.mkdirSync(out, { recursive: true });

// ---- the scans: 181 beams over 180 degrees, a room with a post, deterministic noise ----
const N = 181;
const ANGLE_MIN = Math.fround(-Math.PI / 2);
const ANGLE_INC = Math.fround(Math.PI / 180);
const RANGE_MIN = Math.fround(0.1);
const RANGE_MAX = Math.fround(30.0);
let seed = 12345;
const rand = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);

function roomRange(phi, shift) {
  // Walls x = 4 + shift, y = +-3; a post of radius 0.3 at (2.5, 0.8).
  const c = Math.cos(phi), s = Math.sin(phi);
  let r = Infinity;
  if (c > 1e-9) r = Math.min(r, (4 + shift) / c);
  if (s > 1e-9) r = Math.min(r, 3 / s);
  if (s < -1e-9) r = Math.min(r, -3 / s);
  const px = 2.5, py = 0.8, rho = 0.3;
  const b = px * c + py * s, q = b * b - (px * px + py * py - rho * rho);
  if (q >= 0 && b - Math.sqrt(q) > 0) r = Math.min(r, b - Math.sqrt(q));
  return r;
}

const scans = [];
for (let k = 0; k < 6; ++k) {
  const ranges = [], intensities = [];
  for (let i = 0; i < N; ++i) {
    const phi = ANGLE_MIN + i * ANGLE_INC;
    let r = roomRange(phi, 0.05 * k) + 0.01 * (rand() - 0.5);
    // ROS semantics: NaN and +-inf are no-returns, as are ranges outside [range_min, range_max].
    if (i === 10 + k) r = NaN;
    if (i === 20) r = Infinity;
    if (i === 21) r = -Infinity;
    if (i === 30) r = 0.05;
    if (i === 31) r = 35.0;
    ranges.push(Math.fround(r));
    intensities.push(Math.fround(100 + 50 * rand()));
  }
  scans.push({ sec: 1700000000 + k, nsec: 125000000 * k, ranges, intensities });
}
const valid = (r) => Number.isFinite(r) && r >= RANGE_MIN && r <= RANGE_MAX && r > 0;

// The range file: the same scans, no-returns as nan, float32 values written exactly.
{
  let csv = "# the scans of the bags in this directory (scripts/bag-fixtures/make_fixtures.mjs)\n";
  csv += `# angle_min = ${ANGLE_MIN}\n# angle_increment = ${ANGLE_INC}\n# stamp = first\n`;
  for (const s of scans) {
    const stamp = (s.sec + 1e-9 * s.nsec).toFixed(9);
    csv += stamp + "," + s.ranges.map((r) => (valid(r) ? String(r) : "nan")).join(",") + "\n";
  }
  fs.writeFileSync(path.join(out, "scans.csv"), csv);
}

// ---- message definitions ----
const LASERSCAN_FIELDS = `float32 angle_min
float32 angle_max
float32 angle_increment
float32 time_increment
float32 scan_time
float32 range_min
float32 range_max
float32[] ranges
float32[] intensities
`;
const ROS1_LASERSCAN = `Header header
${LASERSCAN_FIELDS}================================================================================
MSG: std_msgs/Header
uint32 seq
time stamp
string frame_id
`;
const ROS2_LASERSCAN = `std_msgs/Header header
${LASERSCAN_FIELDS}================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
`;
const STRING_DEF = "string data\n";

function laserFields(s) {
  return {
    angle_min: ANGLE_MIN,
    angle_max: Math.fround(ANGLE_MIN + (N - 1) * ANGLE_INC),
    angle_increment: ANGLE_INC,
    time_increment: Math.fround(1 / 75 / 360),
    scan_time: Math.fround(1 / 75),
    range_min: RANGE_MIN,
    range_max: RANGE_MAX,
    ranges: Float32Array.from(s.ranges),
    intensities: Float32Array.from(s.intensities),
  };
}
const ros1Laser = new Ros1Writer(parse(ROS1_LASERSCAN));
const ros1String = new Ros1Writer(parse(STRING_DEF));
const ros2Laser = new Ros2Writer(parse(ROS2_LASERSCAN, { ros2: true }));
const ros2String = new Ros2Writer(parse(STRING_DEF, { ros2: true }));
const ros1Msg = (s, k) =>
  ros1Laser.writeMessage({
    header: { seq: k, stamp: { sec: s.sec, nsec: s.nsec }, frame_id: "base_laser" },
    ...laserFields(s),
  });
const ros2Msg = (s) =>
  ros2Laser.writeMessage({
    header: { stamp: { sec: s.sec, nanosec: s.nsec }, frame_id: "base_laser" },
    ...laserFields(s),
  });

// ---- ROS 1 bags (format 2.0): one chunk per two scans, compressed ----
function u32(v) {
  const b = Buffer.alloc(4);
  b.writeUInt32LE(v >>> 0);
  return b;
}
function u64(v) {
  const b = Buffer.alloc(8);
  b.writeBigUInt64LE(BigInt(v));
  return b;
}
function time(sec, nsec) {
  return Buffer.concat([u32(sec), u32(nsec)]);
}
function field(name, value) {
  const v = Buffer.isBuffer(value) ? value : Buffer.from(value);
  return Buffer.concat([u32(name.length + 1 + v.length), Buffer.from(name + "="), v]);
}
function record(fields, data) {
  const header = Buffer.concat(fields);
  return Buffer.concat([u32(header.length), header, u32(data.length), data]);
}
function opField(op) {
  return field("op", Buffer.from([op]));
}

function writeRos1Bag(file, compression) {
  const conns = [
    { id: 0, topic: "/scan", type: "sensor_msgs/LaserScan", md5: "90c7ef2dc6895d81024acba2ac42f369", def: ROS1_LASERSCAN },
    { id: 1, topic: "/chatter", type: "std_msgs/String", md5: "992ce8a1687cec8c8bd883ec73ca41d1", def: STRING_DEF },
  ];
  const connRecord = (c) =>
    record([opField(0x07), field("conn", u32(c.id)), field("topic", c.topic)],
      Buffer.concat([field("topic", c.topic), field("type", c.type), field("md5sum", c.md5),
        field("message_definition", c.def)]));
  const compress = (data) => {
    if (compression === "bz2") return Buffer.from(compressjs.Bzip2.compressFile(data));
    if (compression === "lz4") return Buffer.from(lz4.compress(data));
    return data;
  };
  const body = [];
  const chunkInfos = [];
  for (let c0 = 0; c0 < scans.length; c0 += 2) {
    const inner = [];
    const counts = new Map();
    const index = new Map();
    const seen = new Set();
    let off = 0;
    const add = (buf) => { inner.push(buf); off += buf.length; };
    for (let k = c0; k < Math.min(scans.length, c0 + 2); ++k) {
      const s = scans[k];
      for (const [c, data] of [[conns[0], ros1Msg(s, k)], [conns[1], ros1String.writeMessage({ data: `scan ${k}` })]]) {
        if (!seen.has(c.id)) { add(connRecord(c)); seen.add(c.id); }
        if (!index.has(c.id)) index.set(c.id, []);
        index.get(c.id).push([s.sec, s.nsec, off]);
        counts.set(c.id, (counts.get(c.id) ?? 0) + 1);
        add(record([opField(0x02), field("conn", u32(c.id)), field("time", time(s.sec, s.nsec))], Buffer.from(data)));
      }
    }
    const raw = Buffer.concat(inner);
    const chunk = record([opField(0x05), field("compression", compression), field("size", u32(raw.length))], compress(raw));
    const chunkPos = body.reduce((a, b) => a + b.length, 0);
    body.push(chunk);
    for (const [id, entries] of index) {
      const data = Buffer.concat(entries.map(([sec, nsec, o]) => Buffer.concat([time(sec, nsec), u32(o)])));
      body.push(record([opField(0x04), field("ver", u32(1)), field("conn", u32(id)), field("count", u32(entries.length))], data));
    }
    const first = scans[c0], last = scans[Math.min(scans.length, c0 + 2) - 1];
    chunkInfos.push({ chunkPos, first, last, counts });
  }
  // Header record, padded so that its size is fixed (index_pos is known once the body is laid out).
  const makeHeader = (indexPos) => {
    const fields = [opField(0x03), field("index_pos", u64(indexPos)), field("conn_count", u32(conns.length)), field("chunk_count", u32(chunkInfos.length))];
    const h = Buffer.concat(fields);
    const pad = 4096 - h.length;
    return Buffer.concat([u32(h.length), h, u32(pad), Buffer.alloc(pad, 0x20)]);
  };
  const headerSize = makeHeader(0).length;
  const bodyStart = 13 + headerSize;
  const bodyBytes = Buffer.concat(body);
  const indexPos = bodyStart + bodyBytes.length;
  const tail = [];
  for (const c of conns) tail.push(connRecord(c));
  for (const ci of chunkInfos) {
    const data = Buffer.concat([...ci.counts].map(([id, n]) => Buffer.concat([u32(id), u32(n)])));
    tail.push(record([opField(0x06), field("ver", u32(1)), field("chunk_pos", u64(bodyStart + ci.chunkPos)),
      field("start_time", time(ci.first.sec, ci.first.nsec)), field("end_time", time(ci.last.sec, ci.last.nsec)),
      field("count", u32(ci.counts.size))], data));
  }
  fs.writeFileSync(file, Buffer.concat([Buffer.from("#ROSBAG V2.0\n"), makeHeader(indexPos), bodyBytes, ...tail]));
}
writeRos1Bag(path.join(out, "scans-bz2.bag"), "bz2");
writeRos1Bag(path.join(out, "scans-lz4.bag"), "lz4");

// ---- MCAP: uncompressed, lz4 and zstd chunks ----
class FileWritable {
  constructor() { this.parts = []; this.size = 0n; }
  async write(buf) { this.parts.push(Buffer.from(buf)); this.size += BigInt(buf.length); }
  position() { return this.size; }
}
await zstd.isLoaded;
async function writeMcap(file, compression) {
  const w = new FileWritable();
  const compressChunk =
    compression === "lz4" ? (d) => ({ compression: "lz4", compressedData: lz4.compress(d) })
    : compression === "zstd" ? (d) => ({ compression: "zstd", compressedData: zstd.compress(d, 3) })
    : undefined;
  const writer = new McapWriter({ writable: w, chunkSize: 4096, compressChunk, useChunks: compression !== "unchunked" });
  await writer.start({ profile: "ros2", library: "scanfeat bag fixtures (@mcap/core)" });
  const laserSchema = await writer.registerSchema({ name: "sensor_msgs/msg/LaserScan", encoding: "ros2msg", data: Buffer.from(ROS2_LASERSCAN) });
  const stringSchema = await writer.registerSchema({ name: "std_msgs/msg/String", encoding: "ros2msg", data: Buffer.from(STRING_DEF) });
  const scan = await writer.registerChannel({ topic: "/scan", schemaId: laserSchema, messageEncoding: "cdr", metadata: new Map() });
  const chat = await writer.registerChannel({ topic: "/chatter", schemaId: stringSchema, messageEncoding: "cdr", metadata: new Map() });
  let seq = 0;
  for (const s of scans) {
    const t = BigInt(s.sec) * 1000000000n + BigInt(s.nsec);
    await writer.addMessage({ channelId: scan, sequence: seq++, logTime: t, publishTime: t, data: ros2Msg(s) });
    await writer.addMessage({ channelId: chat, sequence: seq++, logTime: t, publishTime: t, data: ros2String.writeMessage({ data: "hello" }) });
  }
  await writer.end();
  fs.writeFileSync(file, Buffer.concat(w.parts));
}
await writeMcap(path.join(out, "scans.mcap"), "none");
await writeMcap(path.join(out, "scans-lz4.mcap"), "lz4");
await writeMcap(path.join(out, "scans-zstd.mcap"), "zstd");

// ---- rosbag2 SQLite (.db3) ----
{
  const SQL = await initSqlJs();
  const db = new SQL.Database();
  db.run(`CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
          INSERT INTO schema VALUES (3, 'humble');
          CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                              serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
          CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,
                                timestamp INTEGER NOT NULL, data BLOB NOT NULL);
          CREATE INDEX timestamp_idx ON messages (timestamp ASC);`);
  db.run("INSERT INTO topics VALUES (1, '/chatter', 'std_msgs/msg/String', 'cdr', '')");
  db.run("INSERT INTO topics VALUES (2, '/scan', 'sensor_msgs/msg/LaserScan', 'cdr', '')");
  let id = 1;
  for (const s of scans) {
    const t = BigInt(s.sec) * 1000000000n + BigInt(s.nsec);
    db.run("INSERT INTO messages VALUES (?, 1, ?, ?)", [id++, t.toString(), ros2String.writeMessage({ data: "hi" })]);
    db.run("INSERT INTO messages VALUES (?, 2, ?, ?)", [id++, t.toString(), ros2Msg(s)]);
  }
  fs.writeFileSync(path.join(out, "scans.db3"), Buffer.from(db.export()));
}
console.log(`wrote ${fs.readdirSync(out).length} files to ${out}`);
