#include "ctxmap/bag/rosbag2_reader.hpp"

#include <fmt/format.h>
#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>

#include "ctxmap/bag/merged_reader.hpp"
#include "ctxmap/bag/rosbag2_db3_file.hpp"
#include "ctxmap/bag/rosbag2_metadata.hpp"
#include "ctxmap/core/error.hpp"

namespace fs = std::filesystem;

namespace ctxmap::bag {

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& message) {
  throw core::Error(message, {file.string(), 0, ""});
}

bool has_sqlite_header(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char header[16] = {};
  in.read(header, sizeof header);
  return in.gcount() == sizeof header && std::equal(header, header + 16, "SQLite format 3");
}

// A directory under the system temp directory for decompressed files, removed with the reader.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() /
            fmt::format("ctxmap-rosbag2-{}-{:08x}{:08x}", ::getpid(), rd(), rd());
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Streams a zstd file (rosbag2 "file" compression) into out, in bounded memory.
void zstd_decompress_file(const fs::path& in_path, const fs::path& out_path) {
  std::ifstream in(in_path, std::ios::binary);
  if (!in) fail(in_path, "cannot open file");
  std::ofstream out(out_path, std::ios::binary | std::ios::trunc);
  if (!out) fail(out_path, "cannot create temporary file");
  std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> dctx(ZSTD_createDCtx(), ZSTD_freeDCtx);
  std::vector<char> in_buf(ZSTD_DStreamInSize());
  std::vector<char> out_buf(ZSTD_DStreamOutSize());
  std::size_t rc = 0;
  bool any = false;
  while (in.read(in_buf.data(), static_cast<std::streamsize>(in_buf.size())) || in.gcount() > 0) {
    ZSTD_inBuffer input{in_buf.data(), static_cast<std::size_t>(in.gcount()), 0};
    any = true;
    while (input.pos < input.size) {
      ZSTD_outBuffer output{out_buf.data(), out_buf.size(), 0};
      rc = ZSTD_decompressStream(dctx.get(), &output, &input);
      if (ZSTD_isError(rc)) fail(in_path, std::string("zstd: ") + ZSTD_getErrorName(rc));
      out.write(out_buf.data(), static_cast<std::streamsize>(output.pos));
    }
  }
  if (!any) fail(in_path, "zstd: empty file");
  if (rc != 0) fail(in_path, "zstd: the file is truncated");
  if (!out.flush()) fail(out_path, "cannot write temporary file (disk full?)");
}

// Before version 4 rosbag2 wrote the paths relative to the bag directory's parent.
fs::path resolve(const fs::path& dir, const std::string& listed, int version) {
  const fs::path p(listed);
  if (p.is_absolute()) return p;
  const fs::path inside = dir / p;
  if (version < 4 && !fs::exists(inside) && fs::exists(dir.parent_path() / p))
    return dir.parent_path() / p;
  return inside;
}

class Rosbag2Reader final : public BagReader {
 public:
  Rosbag2Reader(std::unique_ptr<ScratchDir> scratch, std::unique_ptr<BagReader> inner)
      : scratch_(std::move(scratch)), inner_(std::move(inner)), summary_(inner_->summary()) {}

  const BagSummary& summary() const override { return summary_; }
  std::vector<std::string> warnings() const override {
    std::vector<std::string> out = own_warnings_;
    const auto w = inner_->warnings();
    out.insert(out.end(), w.begin(), w.end());
    return out;
  }
  void read(const std::vector<std::size_t>& topics,
            const std::function<bool(const MessageView&)>& visit) override {
    // Topics known only from metadata.yaml have no message to read.
    const std::size_t known = inner_->summary().topics.size();
    std::vector<std::size_t> wanted;
    for (const std::size_t t : topics) {
      if (t >= summary_.topics.size())
        throw core::Error("topic index " + std::to_string(t) + " out of range");
      if (t < known) wanted.push_back(t);
    }
    if (!topics.empty() && wanted.empty()) return;
    inner_->read(wanted, visit);
  }

  void check_against(const Rosbag2Metadata& m, const fs::path& yaml);

 private:
  void warn(const std::string& w) {
    own_warnings_.push_back(w);
    summary_.warnings.push_back(w);
  }

  std::unique_ptr<ScratchDir> scratch_;  // outlives inner_, whose files may lie in it
  std::unique_ptr<BagReader> inner_;
  BagSummary summary_;
  std::vector<std::string> own_warnings_;
};

void Rosbag2Reader::check_against(const Rosbag2Metadata& m, const fs::path& yaml) {
  const std::string where = yaml.string() + ": ";
  if (m.message_count != summary_.message_count)
    warn(where + fmt::format("message_count is {}, the files hold {} messages", m.message_count,
                             summary_.message_count));
  for (const Rosbag2TopicMetadata& listed : m.topics) {
    auto it = std::find_if(summary_.topics.begin(), summary_.topics.end(),
                           [&](const TopicInfo& t) { return t.name == listed.name; });
    if (it == summary_.topics.end()) {
      TopicInfo t;
      t.name = listed.name;
      t.type = listed.type;
      t.message_encoding = listed.serialization_format;
      t.offered_qos = listed.offered_qos_profiles;
      summary_.topics.push_back(t);
      it = summary_.topics.end() - 1;
    }
    if (it->offered_qos.empty()) it->offered_qos = listed.offered_qos_profiles;
    if (it->type != listed.type)
      warn(where + fmt::format("topic {} has type {}, the files say {}", listed.name, listed.type,
                               it->type));
    if (it->message_count != listed.message_count)
      warn(where + fmt::format("topic {} has message_count {}, the files hold {}", listed.name,
                               listed.message_count, it->message_count));
  }
}

std::unique_ptr<BagReader> open_directory(const fs::path& dir, const OpenMcapFile& open_mcap) {
  const fs::path yaml = dir / "metadata.yaml";
  if (!fs::is_regular_file(yaml)) fail(dir, "no metadata.yaml (not a rosbag2 bag directory)");
  const Rosbag2Metadata m = read_rosbag2_metadata(yaml);
  std::vector<std::string> listed = m.relative_file_paths;
  if (listed.empty())
    for (const auto& f : m.files) listed.push_back(f.path);
  const bool mcap = m.storage_identifier == "mcap";
  if (mcap && !open_mcap)
    throw core::Error("MCAP storage, but no MCAP reader was given",
                      {yaml.string(), 0, "rosbag2_bagfile_information.storage_identifier"});
  std::string mode = m.compression_mode;
  std::transform(mode.begin(), mode.end(), mode.begin(), ::tolower);
  std::unique_ptr<ScratchDir> scratch;
  if (mode == "file") scratch = std::make_unique<ScratchDir>();
  std::vector<std::unique_ptr<BagReader>> parts;
  for (std::size_t i = 0; i < listed.size(); ++i) {
    const fs::path file = resolve(dir, listed[i], m.version);
    if (!fs::is_regular_file(file)) fail(file, "listed in metadata.yaml but missing");
    fs::path data = file;
    if (scratch) {
      std::string stem = file.filename().string();
      if (stem.ends_with(".zstd")) stem.resize(stem.size() - 5);
      data = scratch->path() / (std::to_string(i) + "_" + stem);
      zstd_decompress_file(file, data);
    }
    parts.push_back(mcap ? open_mcap(data) : open_rosbag2_db3(data, file.string()));
  }
  MergeOptions options;
  options.storage = mcap ? Storage::kMcap : Storage::kSqlite3;
  options.zstd_messages = mode == "message";
  auto reader =
      std::make_unique<Rosbag2Reader>(std::move(scratch), merge_readers(std::move(parts), options));
  reader->check_against(m, yaml);
  return reader;
}

}  // namespace

std::unique_ptr<BagReader> open_rosbag2(const fs::path& path, OpenMcapFile open_mcap_file) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return open_directory(path, open_mcap_file);
  if (!fs::exists(path, ec)) fail(path, "no such file or directory");
  if (!has_sqlite_header(path))
    fail(path, "not a rosbag2 bag: neither a directory with metadata.yaml nor an SQLite file");
  std::vector<std::unique_ptr<BagReader>> parts;
  parts.push_back(open_rosbag2_db3(path));
  return std::make_unique<Rosbag2Reader>(nullptr, merge_readers(std::move(parts), {}));
}

}  // namespace ctxmap::bag
