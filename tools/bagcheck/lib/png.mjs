// A PNG decoder (non-interlaced, 8 or 16 bits, grey, grey+alpha, RGB, RGBA) on node's zlib, so
// that raw images and 16-bit masks go into bags as the pixels the file holds.
import zlib from "node:zlib";

const SIGNATURE = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
const CHANNELS = { 0: 1, 2: 3, 4: 2, 6: 4 };

function paeth(a, b, c) {
  const p = a + b - c;
  const pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// Undoes the per-row filters in place; returns the unfiltered scanlines without filter bytes.
function unfilter(raw, height, rowBytes, bpp, file) {
  const out = new Uint8Array(height * rowBytes);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (rowBytes + 1)];
    const src = y * (rowBytes + 1) + 1;
    const row = y * rowBytes;
    const prev = row - rowBytes;
    for (let x = 0; x < rowBytes; ++x) {
      const a = x >= bpp ? out[row + x - bpp] : 0;
      const b = y > 0 ? out[prev + x] : 0;
      const c = x >= bpp && y > 0 ? out[prev + x - bpp] : 0;
      const v = raw[src + x];
      let r;
      if (filter === 0) r = v;
      else if (filter === 1) r = v + a;
      else if (filter === 2) r = v + b;
      else if (filter === 3) r = v + ((a + b) >> 1);
      else if (filter === 4) r = v + paeth(a, b, c);
      else throw new Error(`${file}: row ${y}: unknown PNG filter ${filter}`);
      out[row + x] = r & 0xff;
    }
  }
  return out;
}

// {width, height, channels, depth, samples}: samples row-major, Uint8Array or Uint16Array.
export function decodePng(bytes, file = "png") {
  if (bytes.length < 8 || !bytes.subarray(0, 8).equals(SIGNATURE)) throw new Error(`${file}: not a PNG file`);
  let offset = 8, ihdr = null;
  const idat = [];
  while (offset + 8 <= bytes.length) {
    const length = bytes.readUInt32BE(offset);
    const type = bytes.toString("latin1", offset + 4, offset + 8);
    const data = bytes.subarray(offset + 8, offset + 8 + length);
    if (data.length !== length) throw new Error(`${file}: chunk ${type} cut off`);
    if (type === "IHDR") ihdr = data;
    else if (type === "IDAT") idat.push(data);
    else if (type === "IEND") break;
    offset += 12 + length;
  }
  if (!ihdr) throw new Error(`${file}: no IHDR chunk`);
  const width = ihdr.readUInt32BE(0), height = ihdr.readUInt32BE(4);
  const depth = ihdr[8], colour = ihdr[9], interlace = ihdr[12];
  const channels = CHANNELS[colour];
  if (!channels || (depth !== 8 && depth !== 16) || interlace !== 0)
    throw new Error(`${file}: PNG colour type ${colour}, depth ${depth}, interlace ${interlace} not supported`);
  const bpp = (channels * depth) / 8;
  const rowBytes = width * bpp;
  const raw = zlib.inflateSync(Buffer.concat(idat));
  if (raw.length !== height * (rowBytes + 1)) throw new Error(`${file}: image data has ${raw.length} bytes, expected ${height * (rowBytes + 1)}`);
  const bytesOut = unfilter(raw, height, rowBytes, bpp, file);
  if (depth === 8) return { width, height, channels, depth, samples: bytesOut };
  const samples = new Uint16Array(width * height * channels);
  for (let i = 0; i < samples.length; ++i) samples[i] = (bytesOut[2 * i] << 8) | bytesOut[2 * i + 1];
  return { width, height, channels, depth, samples };
}

// An 8-bit PNG as bgr8 bytes (grey replicated, alpha dropped), as OpenCV's imread gives it.
export function pngToBgr8(bytes, file) {
  const img = decodePng(bytes, file);
  if (img.depth !== 8) throw new Error(`${file}: a ${img.depth}-bit PNG is no colour image`);
  const n = img.width * img.height, c = img.channels, s = img.samples;
  const out = new Uint8Array(n * 3);
  for (let i = 0; i < n; ++i) {
    const grey = c < 3;
    out[3 * i] = grey ? s[i * c] : s[i * c + 2];
    out[3 * i + 1] = grey ? s[i * c] : s[i * c + 1];
    out[3 * i + 2] = s[i * c];
  }
  return { width: img.width, height: img.height, data: out };
}

// A 16-bit single-channel PNG (an instance mask) as mono16 little-endian bytes.
export function pngToMono16(bytes, file) {
  const img = decodePng(bytes, file);
  if (img.depth !== 16 || img.channels !== 1) throw new Error(`${file}: not a 16-bit single-channel PNG`);
  const out = new Uint8Array(img.samples.length * 2);
  img.samples.forEach((v, i) => {
    out[2 * i] = v & 0xff;
    out[2 * i + 1] = v >> 8;
  });
  return { width: img.width, height: img.height, data: out };
}
