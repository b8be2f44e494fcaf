// zstd (WebAssembly libzstd) and lz4 (frame format: lz4js compresses, WebAssembly liblz4
// decompresses), as MCAP chunks and rosbag2 message-mode compression use them.
import lz4js from "lz4js";
import lz4Decompress from "@foxglove/wasm-lz4";
import * as zstd from "@foxglove/wasm-zstd";

export async function ready() {
  await zstd.isLoaded;
  await lz4Decompress.isLoaded;
}

export function compress(kind, data) {
  if (kind === "zstd") return new Uint8Array(zstd.compress(data, 3));
  if (kind === "lz4") return Uint8Array.from(lz4js.compress(data));
  throw new Error(`unknown compression '${kind}'`);
}

export function decompress(kind, data, size) {
  if (kind === "zstd") return new Uint8Array(zstd.decompress(data, Number(size)));
  if (kind === "lz4") return new Uint8Array(lz4Decompress(data, Number(size)));
  throw new Error(`unknown compression '${kind}'`);
}

// The content size a zstd frame header states (rosbag2 compresses each message as one frame with
// its size), so that it can be decompressed without knowing the message's length beforehand.
export function zstdFrameContentSize(frame) {
  if (frame.length < 6 || frame[0] !== 0x28 || frame[1] !== 0xb5 || frame[2] !== 0x2f || frame[3] !== 0xfd)
    throw new Error("not a zstd frame");
  const fhd = frame[4];
  const fcsFlag = fhd >> 6, singleSegment = (fhd >> 5) & 1, dictFlag = fhd & 3;
  let offset = 5 + (singleSegment ? 0 : 1) + [0, 1, 2, 4][dictFlag];
  const fcsBytes = [singleSegment ? 1 : 0, 2, 4, 8][fcsFlag];
  if (fcsBytes === 0) throw new Error("zstd frame without content size");
  if (offset + fcsBytes > frame.length) throw new Error("zstd frame header cut off");
  let size = 0n;
  for (let i = fcsBytes - 1; i >= 0; --i) size = (size << 8n) | BigInt(frame[offset + i]);
  return fcsBytes === 2 ? size + 256n : size;
}
