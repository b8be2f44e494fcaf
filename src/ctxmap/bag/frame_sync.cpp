#include "ctxmap/bag/frame_sync.hpp"

#include <algorithm>

namespace ctxmap::bag {

std::int64_t half_median_period_ns(const std::vector<std::int64_t>& stamps_ns) {
  std::vector<std::int64_t> periods;
  for (std::size_t i = 1; i < stamps_ns.size(); ++i)
    if (stamps_ns[i] > stamps_ns[i - 1]) periods.push_back(stamps_ns[i] - stamps_ns[i - 1]);
  if (periods.empty()) return 0;
  auto mid = periods.begin() + static_cast<std::ptrdiff_t>(periods.size() / 2);
  std::nth_element(periods.begin(), mid, periods.end());
  return *mid / 2;
}

}  // namespace ctxmap::bag
