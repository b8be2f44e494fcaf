// Random corruption of a valid recording: opening it (and reading what opened) may fail, but only
// ever with core::Error; any other exception type or a crash is a bug. How fast the parsers reject
// the corruptions is measured by bench/bench_parsers, not asserted here.
#include <gtest/gtest.h>

#include <sstream>

#include "ctxmap/core/rng.hpp"
#include "ctxmap/io/image_header.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/scan_file.hpp"
#include "io_test_util.hpp"
#include "mutation.hpp"

namespace ctxmap::io {
namespace {

namespace fs = std::filesystem;

// Runs f; core::Error is fine, another std::exception fails the test with its message.
template <class F>
void only_core_errors(F&& f, const std::string& what, int iteration, int& errors) {
  try {
    f();
  } catch (const core::Error&) {
    ++errors;
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << " iteration " << iteration << ": non-core exception: " << e.what();
  }
}

TEST(Fuzz, CorruptedFilesOnlyThrowCoreError) {
  test::TempDir tmp;
  const auto dir = tmp / "rec";
  test::write_recording(dir, test::make_info("binary", "png"), /*with_gt=*/true);
  const std::vector<std::string> targets = {"recording.yaml",          "frames.csv",
                                            "scans/front/000001.scan", "images/000002.png",
                                            "gt/objects.yaml",         "gt/poses.csv"};
  std::map<std::string, std::string> original;
  for (const auto& t : targets) original[t] = test::slurp(dir / t);

  core::Rng rng(20240611);
  int errors = 0;
  const int iterations = 600;
  for (int it = 0; it < iterations; ++it) {
    const std::string& target = targets[it % targets.size()];
    const std::string bytes = test::mutate(original[target], rng);
    test::spit(dir / target, bytes);
    only_core_errors([&] { test::open_and_read_all(dir, target); }, target, it, errors);
    if (target.ends_with(".scan")) {
      only_core_errors([&] { read_scan(dir / target); }, "read_scan", it, errors);
      only_core_errors([&] { read_scan_size(dir / target); }, "read_scan_size", it, errors);
    }
    if (target.ends_with(".png")) {
      only_core_errors([&] { read_image_header(dir / target); }, "read_image_header", it, errors);
      std::istringstream in(bytes);
      only_core_errors([&] { read_image_header(in, "mem"); }, "read_image_header(stream)", it,
                       errors);
    }
    test::spit(dir / target, original[target]);
  }
  ASSERT_NO_THROW(Recording::open(dir));
  EXPECT_GT(errors, iterations / 4);  // the mutations do reach the parsers
}

}  // namespace
}  // namespace ctxmap::io
