// Reads a ctxmap recording directly from its files (docs/recording-format.md), without ctxmap:
// recording.yaml, frames.csv, the scan files, the image files and the optional gt/ directory.
import fs from "node:fs";
import path from "node:path";
import { parse as parseYaml } from "yaml";

const SCAN_MAGIC = "CTXSCAN1";
const BEAM_MAGIC = "CTXBEAM1";

// One CSV line into fields (double quotes as the format allows them).
function csvFields(line) {
  const fields = [];
  let field = "";
  let quoted = false;
  for (let i = 0; i < line.length; ++i) {
    const c = line[i];
    if (quoted) {
      if (c === '"' && line[i + 1] === '"') field += '"', ++i;
      else if (c === '"') quoted = false;
      else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ",") fields.push(field), (field = "");
    else field += c;
  }
  fields.push(field);
  return fields;
}

// Rows of a CSV file as objects keyed by the header's column names.
function readCsv(file) {
  const text = fs.readFileSync(file, "utf8").replace(/^\uFEFF/, "");
  const lines = text.split(/\r?\n/).filter((l) => l.length > 0);
  const header = csvFields(lines[0]);
  return lines.slice(1).map((line, n) => {
    const fields = csvFields(line);
    if (fields.length !== header.length) throw new Error(`${file}:${n + 2}: ${fields.length} fields, header has ${header.length}`);
    return Object.fromEntries(header.map((h, i) => [h, fields[i]]));
  });
}

function number(text, where) {
  const v = Number(text);
  if (text.trim() === "" || !Number.isFinite(v)) throw new Error(`${where}: not a number: '${text}'`);
  return v;
}

// The float32 ranges of one scan file, as stored (binary .scan or text .csv).
export function readScan(file) {
  if (file.endsWith(".csv")) {
    const line = fs.readFileSync(file, "utf8").trim();
    const parts = line === "" ? [] : line.split(",");
    return Float32Array.from(parts, (p) => {
      const t = p.trim().toLowerCase();
      if (t === "nan") return NaN;
      if (t === "inf" || t === "infinity" || t === "+inf") return Infinity;
      if (t === "-inf" || t === "-infinity") return -Infinity;
      return Math.fround(number(t, file));
    });
  }
  const bytes = fs.readFileSync(file);
  if (bytes.length < 12 || bytes.toString("latin1", 0, 8) !== SCAN_MAGIC) throw new Error(`${file}: not a ${SCAN_MAGIC} file`);
  const n = bytes.readUInt32LE(8);
  if (bytes.length !== 12 + 4 * n) throw new Error(`${file}: ${bytes.length} bytes, ${n} beams need ${12 + 4 * n}`);
  // A copy into a fresh buffer keeps the bits and gives the float32 alignment a view needs.
  return new Float32Array(new Uint8Array(bytes.subarray(12)).buffer);
}

// The uint16 instance ids of one gt/beams file.
export function readBeams(file) {
  const bytes = fs.readFileSync(file);
  if (bytes.length < 12 || bytes.toString("latin1", 0, 8) !== BEAM_MAGIC) throw new Error(`${file}: not a ${BEAM_MAGIC} file`);
  const n = bytes.readUInt32LE(8);
  if (bytes.length !== 12 + 2 * n) throw new Error(`${file}: ${bytes.length} bytes, ${n} ids need ${12 + 2 * n}`);
  return Array.from({ length: n }, (_, i) => bytes.readUInt16LE(12 + 2 * i));
}

function xyzRpy(node) {
  const keys = ["x", "y", "z", "roll", "pitch", "yaw"];
  return Object.fromEntries(keys.map((k) => [k, Number(node?.[k] ?? 0)]));
}

function calibration(cal) {
  const cam = cal.camera;
  const d = cam.distortion ?? {};
  return {
    camera: {
      name: cam.name ?? "camera",
      width: Number(cam.width),
      height: Number(cam.height),
      fx: Number(cam.fx),
      fy: Number(cam.fy),
      cx: Number(cam.cx),
      cy: Number(cam.cy),
      distortion: ["k1", "k2", "p1", "p2", "k3"].map((k) => Number(d[k] ?? 0)),
      base_to_camera: xyzRpy(cam.base_to_camera),
    },
    lasers: (cal.lasers ?? []).map((l) => ({
      name: String(l.name),
      base_to_laser: xyzRpy(l.base_to_laser),
      angle_min: Number(l.angle_min),
      angle_max: Number(l.angle_max),
      angle_increment: Number(l.angle_increment),
      range_min: Number(l.range_min),
      range_max: Number(l.range_max),
    })),
  };
}

function frames(dir, lasers) {
  return readCsv(path.join(dir, "frames.csv")).map((row, n) => {
    const where = `frames.csv:${n + 2}`;
    if (!/^-?\d+$/.test(row.stamp_ns)) throw new Error(`${where}: stamp_ns: not an integer`);
    return {
      index: Number(row.index),
      stamp_ns: BigInt(row.stamp_ns),
      odom: { x: number(row.odom_x, where), y: number(row.odom_y, where), theta: number(row.odom_theta, where) },
      image: row.image ? path.join(dir, row.image) : "",
      scans: lasers.map((l) => (row[`scan_${l.name}`] ? path.join(dir, row[`scan_${l.name}`]) : "")),
    };
  });
}

function groundTruth(dir, frameList, lasers) {
  const gt = path.join(dir, "gt");
  if (!fs.existsSync(gt)) return null;
  const read = (name) => (fs.existsSync(path.join(gt, name)) ? fs.readFileSync(path.join(gt, name), "utf8") : null);
  const posesFile = path.join(gt, "poses.csv");
  const poses = fs.existsSync(posesFile)
    ? readCsv(posesFile).map((r, n) => ({
        x: number(r.x, `gt/poses.csv:${n + 2}`),
        y: number(r.y, `gt/poses.csv:${n + 2}`),
        theta: number(r.theta, `gt/poses.csv:${n + 2}`),
      }))
    : null;
  if (poses && poses.length !== frameList.length) throw new Error(`gt/poses.csv: ${poses.length} rows, frames.csv has ${frameList.length}`);
  const pad = (i) => String(i).padStart(6, "0");
  const existing = (file) => (fs.existsSync(file) ? file : "");
  return {
    poses,
    objects: read("objects.yaml"),
    scene: read("scene.yaml"),
    mask: (frame) => existing(path.join(gt, "masks", `${pad(frame.index)}.png`)),
    beams: (frame, laser) => existing(path.join(gt, "beams", laser, `${pad(frame.index)}.beams`)),
    lasers,
  };
}

export function openRecording(dir) {
  const yaml = parseYaml(fs.readFileSync(path.join(dir, "recording.yaml"), "utf8"));
  if (yaml?.format !== "ctxmap-recording") throw new Error(`${dir}/recording.yaml: not a ctxmap recording`);
  if (yaml.format_version !== 1) throw new Error(`${dir}/recording.yaml: format_version ${yaml.format_version}, this reads 1`);
  const cal = calibration(yaml.calibration);
  const frameList = frames(dir, cal.lasers);
  return {
    dir,
    name: yaml.name ?? "",
    laserHz: Number(yaml.rates?.laser_hz ?? 0),
    calibration: cal,
    frames: frameList,
    gt: groundTruth(dir, frameList, cal.lasers),
  };
}
