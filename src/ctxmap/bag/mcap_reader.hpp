#pragma once
// Reads an MCAP file (https://mcap.dev/spec) as a BagReader. An indexed file (Footer -> summary
// with chunk indexes) is read chunk by chunk in message_start_time order, messages of overlapping
// chunks merged into log-time order; a file without summary or footer, or one cut short by a
// crashed recorder, is scanned sequentially, with a warning saying where its readable part ends.
//
// Per-topic byte counts: from the message indexes when every chunk has them (each message's size
// is the gap to the next indexed record in its chunk, less the Message record's 31 bytes of
// framing; a Schema or Channel record written inside a chunk between two messages adds its size to
// the message before it), otherwise from a scan of every chunk at open.
//
// CRCs checked when non-zero: each chunk's uncompressed_crc, the Footer's summary CRC at open, and
// the DataEnd data-section CRC whenever a read covers the data section from its start in file
// order (a sequential scan, or an indexed read of every topic whose chunks lie in file order).
#include <filesystem>
#include <memory>

#include "ctxmap/bag/bag.hpp"

namespace ctxmap::bag {

// Throws core::Error naming the file (and byte offset) when it is not MCAP or is damaged in a way
// that leaves nothing to read.
std::unique_ptr<BagReader> open_mcap(const std::filesystem::path& path);

}  // namespace ctxmap::bag
