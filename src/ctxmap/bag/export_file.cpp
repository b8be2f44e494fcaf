#include <system_error>

#include "ctxmap/bag/export.hpp"
#include "ctxmap/core/error.hpp"

// Kept apart from export.cpp so that programs that only build messages (the tests' capturing
// writer) do not pull in the bag writers.
namespace ctxmap::bag {

void export_bag(const io::Recording& recording, const std::filesystem::path& out,
                const ExportOptions& options, bool overwrite) {
  validate(options);
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(std::filesystem::symlink_status(out, ec)))
    throw core::Error("already exists (pass --force to replace it)", {out.string(), 0, ""});
  const std::unique_ptr<BagWriter> writer = create_bag(out, writer_options(options), overwrite);
  export_bag(recording, *writer, options);
  writer->close();
}

}  // namespace ctxmap::bag
