// Random corruption of a valid recording: opening it (and reading what opened) may fail, but only
// ever with core::Error; any other exception type or a crash is a bug.
#include <gtest/gtest.h>

#include <chrono>
#include <sstream>

#include "ctxmap/core/rng.hpp"
#include "ctxmap/io/image_header.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/scan_file.hpp"
#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

namespace fs = std::filesystem;

std::string mutate(std::string s, core::Rng& rng) {
  const int edits = 1 + static_cast<int>(rng.next_u64() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t pos = s.empty() ? 0 : rng.next_u64() % s.size();
    switch (rng.next_u64() % 6) {
      case 0:  // truncate
        s.resize(pos);
        break;
      case 1:  // flip bits
        if (!s.empty()) s[pos] = static_cast<char>(s[pos] ^ (1 << (rng.next_u64() % 8)));
        break;
      case 2:  // random byte
        if (!s.empty()) s[pos] = static_cast<char>(rng.next_u64() & 0xFF);
        break;
      case 3:  // insert a byte likely to matter to a parser
        s.insert(pos, 1, ",:\n\"-[{0 9.e\xff"[rng.next_u64() % 14]);
        break;
      case 4:  // delete a run
        s.erase(pos, 1 + rng.next_u64() % 8);
        break;
      case 5:  // duplicate a run
        s.insert(pos, s.substr(pos, 1 + rng.next_u64() % 16));
        break;
    }
  }
  return s;
}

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
  const auto start = std::chrono::steady_clock::now();
  int errors = 0;
  const int iterations = 600;
  for (int it = 0; it < iterations; ++it) {
    const std::string& target = targets[it % targets.size()];
    const std::string bytes = mutate(original[target], rng);
    test::spit(dir / target, bytes);
    only_core_errors(
        [&] {
          const Recording r = Recording::open(dir);
          for (std::size_t f = 0; f < r.frames().size(); ++f) {
            for (std::size_t k = 0; k < r.calibration().lasers.size(); ++k) {
              r.load_scan(f, k);
              r.load_gt_beams(f, k);
            }
            if (target.starts_with("images/")) r.load_image(f);
          }
        },
        target, it, errors);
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
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 8.0);
}

}  // namespace
}  // namespace ctxmap::io
