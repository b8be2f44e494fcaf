// MCAP bags through @mcap/core: McapWriter (chunked, compressed, with message indexes, chunk
// indexes, statistics and summary offsets) and McapIndexedReader (which needs the summary and the
// indexes, so a bag without them fails here instead of being read by a scan).
import fs from "node:fs";
import { McapIndexedReader, McapWriter } from "@mcap/core";
import { compress, decompress } from "./compression.mjs";
import { definitionText, readerFor } from "./definitions.mjs";
import { LATCHED, TRANSIENT_LOCAL_QOS } from "./bag_messages.mjs";

class FileWritable {
  constructor(fd) {
    this.fd = fd;
    this.offset = 0n;
  }
  async write(buffer) {
    fs.writeSync(this.fd, buffer);
    this.offset += BigInt(buffer.byteLength);
  }
  position() {
    return this.offset;
  }
}

class FileReadable {
  constructor(fd) {
    this.fd = fd;
  }
  async size() {
    return BigInt(fs.fstatSync(this.fd).size);
  }
  async read(offset, size) {
    const out = new Uint8Array(Number(size));
    const n = fs.readSync(this.fd, out, 0, out.length, Number(offset));
    if (n !== out.length) throw new Error(`read ${n} of ${out.length} bytes at ${offset}`);
    return out;
  }
}

export async function writeMcap(file, messages, { compression = "none", chunkSize = 256 * 1024 } = {}) {
  const fd = fs.openSync(file, "w");
  const compressChunk = compression === "none" ? undefined : (data) => ({ compression, compressedData: compress(compression, data) });
  const writer = new McapWriter({ writable: new FileWritable(fd), chunkSize, compressChunk });
  await writer.start({ profile: "ros2", library: "ctxmap-bagcheck (@mcap/core)" });
  const channels = new Map();
  const sequences = new Map();
  let count = 0;
  for (const m of messages) {
    if (!channels.has(m.topic)) {
      const schemaId = await writer.registerSchema({ name: m.type, encoding: "ros2msg", data: new TextEncoder().encode(definitionText(m.type)) });
      const metadata = new Map([["offered_qos_profiles", LATCHED.has(m.topic) ? TRANSIENT_LOCAL_QOS : ""]]);
      channels.set(m.topic, await writer.registerChannel({ topic: m.topic, schemaId, messageEncoding: "cdr", metadata }));
      sequences.set(m.topic, 0);
    }
    const sequence = sequences.get(m.topic);
    sequences.set(m.topic, sequence + 1);
    const data = m.data;
    await writer.addMessage({ channelId: channels.get(m.topic), sequence, logTime: m.logTime, publishTime: m.logTime, data });
    ++count;
  }
  await writer.end();
  fs.closeSync(fd);
  return count;
}

function summaryOf(reader) {
  const chunks = reader.chunkIndexes;
  return {
    storage: "mcap",
    profile: reader.header.profile,
    library: reader.header.library,
    chunks: chunks.length,
    chunk_compressions: [...new Set(chunks.map((c) => c.compression))].sort(),
    chunks_with_message_index: chunks.filter((c) => c.messageIndexOffsets.size > 0).length,
    has_statistics: reader.statistics != undefined,
    message_count: reader.statistics ? reader.statistics.messageCount.toString() : null,
    summary_offsets: reader.summaryOffsetsByOpcode.size,
    channels: [...reader.channelsById.values()].map((c) => {
      const schema = reader.schemasById.get(c.schemaId);
      return { topic: c.topic, type: schema?.name ?? "", schema_encoding: schema?.encoding ?? "", message_encoding: c.messageEncoding };
    }),
  };
}

// {summary, messages}: messages is an async generator of {topic, type, logTime, decoded} in log
// time order, decoded from each channel's own schema.
export async function readMcap(file) {
  const fd = fs.openSync(file, "r");
  const decompressHandlers = {
    zstd: (data, size) => decompress("zstd", data, size),
    lz4: (data, size) => decompress("lz4", data, size),
  };
  const reader = await McapIndexedReader.Initialize({ readable: new FileReadable(fd), decompressHandlers });
  const summary = summaryOf(reader);
  async function* messages() {
    for await (const m of reader.readMessages({ validateCrcs: true })) {
      const channel = reader.channelsById.get(m.channelId);
      const schema = reader.schemasById.get(channel.schemaId);
      if (channel.messageEncoding !== "cdr" || schema?.encoding !== "ros2msg") {
        yield { topic: channel.topic, type: schema?.name ?? "", logTime: m.logTime, decoded: null };
        continue;
      }
      const decoded = readerFor(schema.name, new TextDecoder().decode(schema.data)).readMessage(m.data);
      yield { topic: channel.topic, type: schema.name, logTime: m.logTime, decoded };
    }
    fs.closeSync(fd);
  }
  return { summary, messages: messages() };
}
