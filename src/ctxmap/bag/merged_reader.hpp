#pragma once
// Several bag files read as one bag (the files of a split rosbag2 bag): topics unified by name,
// type and encoding, counts summed, messages in log-time order across the files (equal times in
// file order).
#include <memory>
#include <string>
#include <vector>

#include "ctxmap/bag/bag.hpp"

namespace ctxmap::bag {

struct MergeOptions {
  Storage storage = Storage::kSqlite3;
  // rosbag2 "message" compression: every payload is a zstd frame, decompressed before visit.
  bool zstd_messages = false;
};

// Files whose log-time ranges follow one another (what rosbag2 splitting writes) are read one
// after the other. Overlapping files are merged message by message: each is read on a thread of
// its own that hands over one message at a time, so memory stays that of the part readers.
// summary().files lists the parts' files in order. A payload that is not a valid zstd frame
// (zstd_messages) throws core::Error naming the part's file and the message's log time.
std::unique_ptr<BagReader> merge_readers(std::vector<std::unique_ptr<BagReader>> parts,
                                         MergeOptions options);

}  // namespace ctxmap::bag
