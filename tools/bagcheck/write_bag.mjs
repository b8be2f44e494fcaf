#!/usr/bin/env node
// Writes a ctxmap recording as a ROS 2 bag with the npm libraries alone (an independent writer
// for the ctxmap import checks): MCAP through @mcap/core or a rosbag2 sqlite3 directory through
// better-sqlite3, messages serialized by @foxglove/rosmsg2-serialization.
//
//   node write_bag.mjs REC OUT --storage mcap|sqlite3 --compression none|zstd|lz4 [--images jpeg|raw]
import fs from "node:fs";
import path from "node:path";
import { recordingMessages } from "./lib/bag_messages.mjs";
import { ready } from "./lib/compression.mjs";
import { writerFor } from "./lib/definitions.mjs";
import { writeMcap } from "./lib/mcap_bag.mjs";
import { openRecording } from "./lib/recording.mjs";
import { writeSqlite } from "./lib/sqlite_bag.mjs";

const USAGE = "usage: write_bag.mjs REC OUT --storage mcap|sqlite3 --compression none|zstd|lz4 [--images jpeg|raw] [--chunk-size BYTES]";
const CHOICES = { storage: ["mcap", "sqlite3"], compression: ["none", "zstd", "lz4"], images: ["jpeg", "raw"] };

function parseArgs(argv) {
  const opts = { storage: "mcap", compression: "none", images: "jpeg", chunkSize: 256 * 1024 };
  const positional = [];
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (!a.startsWith("--")) {
      positional.push(a);
      continue;
    }
    const key = a.slice(2);
    const value = argv[++i];
    if (value === undefined) throw new Error(`${a} needs a value\n${USAGE}`);
    if (key === "chunk-size") opts.chunkSize = Number(value);
    else if (CHOICES[key]?.includes(value)) opts[key] = value;
    else throw new Error(`${a} ${value}: unknown option or value\n${USAGE}`);
  }
  if (positional.length !== 2) throw new Error(USAGE);
  return { rec: positional[0], out: positional[1], ...opts };
}

function* serialized(messages) {
  for (const m of messages) yield { ...m, data: writerFor(m.type).writeMessage(m.message) };
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  if (fs.existsSync(args.out)) throw new Error(`${args.out}: exists`);
  await ready();
  const rec = openRecording(args.rec);
  const messages = serialized(recordingMessages(rec, { images: args.images }));
  // Written beside the target under a temporary name and renamed when complete.
  const staging = path.join(path.dirname(path.resolve(args.out)), `.${path.basename(args.out)}.tmp-${process.pid}`);
  let count;
  try {
    if (args.storage === "mcap") count = await writeMcap(staging, messages, args);
    else count = writeSqlite(staging, messages, { compression: args.compression, name: path.basename(args.out) });
    fs.renameSync(staging, args.out);
  } catch (e) {
    fs.rmSync(staging, { recursive: true, force: true });
    throw e;
  }
  console.log(`write_bag: ${args.out}: ${count} messages, ${args.storage}, ${args.compression}, images ${args.images}`);
}

main().catch((e) => {
  console.error(`write_bag: ${e.message}`);
  process.exit(1);
});
