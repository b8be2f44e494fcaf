#pragma once
// The corruptions of the io fuzz test, shared with bench/bench_parsers.cpp so the benchmark times
// exactly what the test feeds the parsers.

#include <filesystem>
#include <string>

#include "ctxmap/core/rng.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::io::test {

// One to four random edits of the kinds that break parsers: truncation, bit flips, random or
// syntax bytes, deleted and duplicated runs.
inline std::string mutate(std::string s, core::Rng& rng) {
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

// Opens the recording and reads everything the mutated `target` feeds (scans and ground-truth
// beams of every frame, images when an image was mutated).
inline void open_and_read_all(const std::filesystem::path& dir, const std::string& target) {
  const Recording r = Recording::open(dir);
  for (std::size_t f = 0; f < r.frames().size(); ++f) {
    for (std::size_t k = 0; k < r.calibration().lasers.size(); ++k) {
      r.load_scan(f, k);
      r.load_gt_beams(f, k);
    }
    if (target.starts_with("images/")) r.load_image(f);
  }
}

}  // namespace ctxmap::io::test
