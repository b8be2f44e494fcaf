// rosbag2 sqlite3 bags through better-sqlite3: a directory with metadata.yaml and .db3 files
// (topics and messages tables, as rosbag2's sqlite3 storage plugin lays them out), with optional
// message-mode zstd compression (each message's CDR bytes one zstd frame).
import fs from "node:fs";
import path from "node:path";
import Database from "better-sqlite3";
import { parse as parseYaml, stringify } from "yaml";
import { compress, decompress, zstdFrameContentSize } from "./compression.mjs";
import { definitionText, isKnownType, readerFor } from "./definitions.mjs";
import { LATCHED, TRANSIENT_LOCAL_QOS } from "./bag_messages.mjs";

const SCHEMA = `
CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);
CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
  serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL,
  type_description_hash TEXT NOT NULL DEFAULT '');
CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL,
  encoding TEXT NOT NULL, encoded_message_definition TEXT NOT NULL, type_description_hash TEXT NOT NULL);
CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, data BLOB NOT NULL);
CREATE INDEX timestamp_idx ON messages (timestamp ASC);
`;

function metadataYaml(db3, topics, first, last, count, compression) {
  const span = { nanoseconds: count > 0 ? last - first : 0n };
  const start = { nanoseconds_since_epoch: count > 0 ? first : 0n };
  const info = {
    version: 7,
    storage_identifier: "sqlite3",
    duration: span,
    starting_time: start,
    message_count: count,
    topics_with_message_count: [...topics.values()].map((t) => ({
      topic_metadata: { name: t.name, type: t.type, serialization_format: "cdr", offered_qos_profiles: t.qos, type_description_hash: "" },
      message_count: t.count,
    })),
    compression_format: compression === "none" ? "" : compression,
    compression_mode: compression === "none" ? "" : "MESSAGE",
    relative_file_paths: [db3],
    files: [{ path: db3, starting_time: start, duration: span, message_count: count }],
    custom_data: null,
  };
  return stringify({ rosbag2_bagfile_information: info }, { lineWidth: 0, aliasDuplicateObjects: false });
}

// Writes the bag directory `dir` (it must not exist) from serialized messages.
export function writeSqlite(dir, messages, { compression = "none", name = path.basename(dir) } = {}) {
  if (compression !== "none" && compression !== "zstd") throw new Error(`sqlite3 bags: compression '${compression}' (rosbag2 has none or zstd)`);
  fs.mkdirSync(dir);
  const db3 = `${name}_0.db3`;
  const db = new Database(path.join(dir, db3));
  db.exec(SCHEMA);
  db.prepare("INSERT INTO schema VALUES (4, 'jazzy')").run();
  const addTopic = db.prepare("INSERT INTO topics(id, name, type, serialization_format, offered_qos_profiles) VALUES (?, ?, ?, 'cdr', ?)");
  const addDefinition = db.prepare("INSERT INTO message_definitions(topic_type, encoding, encoded_message_definition, type_description_hash) VALUES (?, 'ros2msg', ?, '')");
  const addMessage = db.prepare("INSERT INTO messages(topic_id, timestamp, data) VALUES (?, ?, ?)");
  const topics = new Map();
  const types = new Set();
  let first = 0n, last = 0n, count = 0;
  db.transaction(() => {
    for (const m of messages) {
      if (!topics.has(m.topic)) {
        const t = { id: topics.size + 1, name: m.topic, type: m.type, qos: LATCHED.has(m.topic) ? TRANSIENT_LOCAL_QOS : "", count: 0 };
        topics.set(m.topic, t);
        addTopic.run(t.id, t.name, t.type, t.qos);
        if (!types.has(m.type)) types.add(m.type), addDefinition.run(m.type, definitionText(m.type));
      }
      const data = compression === "none" ? m.data : compress(compression, m.data);
      addMessage.run(topics.get(m.topic).id, m.logTime, Buffer.from(data.buffer, data.byteOffset, data.byteLength));
      topics.get(m.topic).count += 1;
      if (count === 0 || m.logTime < first) first = m.logTime;
      if (count === 0 || m.logTime > last) last = m.logTime;
      ++count;
    }
  })();
  const yamlText = metadataYaml(db3, topics, first, last, count, compression);
  db.prepare("INSERT INTO metadata(metadata_version, metadata) VALUES (7, ?)").run(yamlText);
  db.close();
  fs.writeFileSync(path.join(dir, "metadata.yaml"), yamlText);
  return count;
}

function bagFiles(bag) {
  if (fs.statSync(bag).isFile()) return { files: [bag], info: {} };
  const meta = path.join(bag, "metadata.yaml");
  if (!fs.existsSync(meta)) throw new Error(`${bag}: no metadata.yaml`);
  const info = parseYaml(fs.readFileSync(meta, "utf8"), { intAsBigInt: true }).rosbag2_bagfile_information;
  if (info.storage_identifier !== "sqlite3") throw new Error(`${meta}: storage_identifier ${info.storage_identifier}`);
  return { files: info.relative_file_paths.map((f) => path.join(bag, f)), info };
}

export async function readSqlite(bag) {
  const { files, info } = bagFiles(bag);
  const mode = info.compression_mode ?? "";
  const format = info.compression_format ?? "";
  if (mode === "FILE") throw new Error(`${bag}: file-mode compression is not read here`);
  if (mode === "MESSAGE" && format !== "zstd") throw new Error(`${bag}: message compression '${format}'`);
  const summary = {
    storage: "sqlite3",
    files: files.map((f) => path.basename(f)),
    metadata_version: info.version != null ? Number(info.version) : null,
    compression_format: format,
    compression_mode: mode,
    message_count: info.message_count != null ? info.message_count.toString() : null,
    topics: (info.topics_with_message_count ?? []).map((t) => ({ topic: t.topic_metadata.name, type: t.topic_metadata.type, count: Number(t.message_count) })),
  };
  async function* messages() {
    for (const file of files) {
      const db = new Database(file, { readonly: true, fileMustExist: true });
      const topics = new Map(db.prepare("SELECT id, name, type, serialization_format FROM topics").all().map((t) => [t.id, t]));
      const rows = db.prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id").safeIntegers(true);
      for (const row of rows.iterate()) {
        const topic = topics.get(Number(row.topic_id));
        let data = new Uint8Array(row.data);
        if (mode === "MESSAGE") data = decompress("zstd", data, zstdFrameContentSize(data));
        const known = topic.serialization_format === "cdr" && isKnownType(topic.type);
        const decoded = known ? readerFor(topic.type).readMessage(data) : null;
        yield { topic: topic.name, type: topic.type, logTime: row.timestamp, decoded };
      }
      db.close();
    }
  }
  return { summary, messages: messages() };
}
