#include "ctxmap/io/atomic_write.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include "ctxmap/core/error.hpp"

namespace fs = std::filesystem;

namespace ctxmap::io {

namespace {

[[noreturn]] void fail(const fs::path& path, const std::string& message) {
  throw core::Error(message, {path.string(), 0, ""});
}

void write_all(int fd, std::string_view bytes, const fs::path& path) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail(path, std::string("cannot write file: ") + std::strerror(err));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace

fs::path sibling_temp_path(const fs::path& path, std::string_view tag) {
  // random_device alone: the suffix only has to differ between concurrent writers, and must not
  // depend on any seed that would make two processes pick the same name.
  thread_local std::mt19937_64 gen(std::random_device{}());
  fs::path p = path;
  if (!p.has_filename()) p = p.parent_path();  // "dir/" names the directory itself
  return p.parent_path() /
         fmt::format("{}.{}-{}-{:016x}", p.filename().string(), tag, ::getpid(), gen());
}

void write_file(const fs::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, std::string("cannot create file: ") + std::strerror(errno));
  write_all(fd, bytes, path);
  if (::close(fd) != 0) fail(path, std::string("cannot write file: ") + std::strerror(errno));
}

void write_file_atomic(const fs::path& path, std::string_view bytes) {
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec)
      fail(path, "cannot create directory " + path.parent_path().string() + ": " + ec.message());
  }
  const fs::path tmp = sibling_temp_path(path, "tmp");
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, std::string("cannot create temporary file: ") + std::strerror(errno));
  try {
    write_all(fd, bytes, path);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  // Flush to disk before the rename: otherwise a power loss can leave the new name with no data.
  const bool synced = ::fsync(fd) == 0;
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    const int err = errno;
    fs::remove(tmp, ec);
    fail(path, std::string("cannot write file: ") + std::strerror(err));
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    fail(path, "cannot rename temporary file into place: " + ec.message());
  }
}

std::string read_file(const fs::path& path) {
  // An ifstream opens a directory and reads nothing: say what is wrong instead of "empty".
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(path, "is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(path, "cannot read file");
  return std::move(ss).str();
}

StagingDir::StagingDir(fs::path target) : target_(std::move(target)) {
  if (!target_.has_filename()) target_ = target_.parent_path();
  std::error_code ec;
  if (target_.has_parent_path()) {
    fs::create_directories(target_.parent_path(), ec);
    if (ec) fail(target_, "cannot create parent directory: " + ec.message());
  }
  path_ = sibling_temp_path(target_, "tmp");
  if (!fs::create_directory(path_, ec) || ec)
    fail(path_, "cannot create staging directory" + (ec ? ": " + ec.message() : std::string()));
}

StagingDir::~StagingDir() {
  if (committed_) return;
  std::error_code ec;  // a destructor must not throw; a left-over temp dir is the lesser evil
  fs::remove_all(path_, ec);
}

void StagingDir::commit(bool replace_existing) {
  if (committed_) fail(target_, "staging directory already committed");
  std::error_code ec;
  const bool exists = fs::exists(fs::symlink_status(target_));
  fs::path old;
  if (exists) {
    if (!replace_existing) fail(target_, "target already exists (not replacing it)");
    old = sibling_temp_path(target_, "old");
    fs::rename(target_, old, ec);
    if (ec) fail(target_, "cannot move the existing target aside: " + ec.message());
  }
  fs::rename(path_, target_, ec);
  if (ec) {
    std::error_code ignored;
    if (!old.empty()) fs::rename(old, target_, ignored);
    fail(target_, "cannot rename " + path_.string() + " into place: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);  // the new data is in place; a left-over is harmless
}

}  // namespace ctxmap::io
