#pragma once
// A fresh directory under the system temp dir for one test, removed with everything in it when the
// object goes out of scope (also when an assertion fails half-way through the test).

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <random>
#include <string>

namespace ctxmap::testing {

class TempDir {
 public:
  // tag shows up in the directory name, to tell left-overs of a crashed test apart.
  explicit TempDir(const std::string& tag = "test") {
    static std::atomic<int> counter{0};
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("ctxmap-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) +
             "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace ctxmap::testing
