#include <system_error>

#include "ctxmap/bag/export.hpp"
#include "ctxmap/bag/mcap_writer.hpp"
#include "ctxmap/bag/rosbag2_writer.hpp"
#include "ctxmap/core/error.hpp"

// Kept apart from export.cpp so that programs that only build messages (the tests' capturing
// writer) do not pull in the bag writers.
namespace ctxmap::bag {
namespace {

// The writers themselves rather than create_bag, which only dispatches to them the same way.
std::unique_ptr<BagWriter> create_writer(const std::filesystem::path& out,
                                         const ExportOptions& options, bool overwrite) {
  const WriterOptions w = writer_options(options);
  if (options.storage == Storage::kSqlite3) return create_rosbag2_sqlite(out, w, overwrite);
  return create_mcap(out, w, overwrite);
}

}  // namespace

void export_bag(const io::Recording& recording, const std::filesystem::path& out,
                const ExportOptions& options, bool overwrite) {
  validate(options);
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(std::filesystem::symlink_status(out, ec)))
    throw core::Error("already exists (pass --force to replace it)", {out.string(), 0, ""});
  const std::unique_ptr<BagWriter> writer = create_writer(out, options, overwrite);
  export_bag(recording, *writer, options);
  writer->close();
}

}  // namespace ctxmap::bag
