#!/usr/bin/env node
// Reads a ROS 2 bag with the npm libraries alone (an independent reader for the ctxmap
// export-bag checks) and prints JSON lines: first {"bag": summary}, then one line per message in
// log-time order with its topic, type, log time, header and decoded values (lib/message_json.mjs).
//
//   node read_bag.mjs BAG        (an .mcap file, or a rosbag2 sqlite3 directory or .db3 file)
import fs from "node:fs";
import { ready } from "./lib/compression.mjs";
import { readMcap } from "./lib/mcap_bag.mjs";
import { jsonLine, messageLine } from "./lib/message_json.mjs";
import { readSqlite } from "./lib/sqlite_bag.mjs";

function isMcap(file) {
  if (!fs.statSync(file).isFile()) return false;
  const fd = fs.openSync(file, "r");
  const head = Buffer.alloc(8);
  fs.readSync(fd, head, 0, 8, 0);
  fs.closeSync(fd);
  return head.toString("latin1", 1, 5) === "MCAP" && head[0] === 0x89;
}

async function main() {
  const bag = process.argv[2];
  if (!bag || process.argv.length !== 3) throw new Error("usage: read_bag.mjs BAG");
  await ready();
  const { summary, messages } = isMcap(bag) ? await readMcap(bag) : await readSqlite(bag);
  const out = [jsonLine({ bag: summary })];
  for await (const m of messages) {
    out.push(m.decoded ? messageLine(m.topic, m.type, m.logTime, m.decoded) : jsonLine({ topic: m.topic, type: m.type, log_time: m.logTime, undecoded: true }));
    if (out.length >= 256) process.stdout.write(out.splice(0).join("\n") + "\n");
  }
  if (out.length) process.stdout.write(out.join("\n") + "\n");
}

main().catch((e) => {
  console.error(`read_bag: ${e.message}`);
  process.exit(1);
});
