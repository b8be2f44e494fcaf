#include "ctxmap/core/progress.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <thread>
#include <vector>

namespace ctxmap::core {
namespace {

TEST(Progress, DisabledPrintsNothing) {
  std::ostringstream out;
  {
    Progress p("mapping", 10, "frames", out, false);
    for (int i = 0; i < 5; ++i) p.tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
    p.tick(2);
    EXPECT_EQ(p.done(), 7u);
    p.finish();
  }
  {
    Progress unfinished("mapping", 10, "frames", out, false);
    unfinished.tick();
  }
  EXPECT_EQ(out.str(), "");
}

TEST(Progress, FinalLineHasLabelCountsAndNewline) {
  std::ostringstream out;
  {
    Progress p("mapping", 5, "scans", out, true);
    p.tick();
    p.tick(2);
    EXPECT_EQ(p.done(), 3u);
    p.finish();
    const std::string s = out.str();
    ASSERT_FALSE(s.empty());
    EXPECT_NE(s.find("mapping"), std::string::npos) << s;
    EXPECT_NE(s.find("3/5 scans"), std::string::npos) << s;
    EXPECT_EQ(s.back(), '\n') << s;
    EXPECT_EQ(s.find('\n'), s.size() - 1) << "exactly one newline: " << s;
    // The final line reports the elapsed time, not an ETA.
    const std::string last = s.substr(s.rfind('\r') + 1);
    EXPECT_EQ(last.find("ETA"), std::string::npos) << last;
    EXPECT_NE(last.find("/s"), std::string::npos) << last;
    // finish() prints only once.
    p.finish();
    EXPECT_EQ(out.str(), s);
  }
  // The destructor after finish() adds nothing.
  EXPECT_EQ(out.str().find('\n'), out.str().size() - 1);
}

TEST(Progress, RedrawsWithEtaWhileRunning) {
  std::ostringstream out;
  Progress p("load", 100, "frames", out, true);
  p.tick();
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  p.tick();
  const std::string s = out.str();
  EXPECT_NE(s.find("load  2/100 frames"), std::string::npos) << s;
  EXPECT_NE(s.find("ETA"), std::string::npos) << s;
  EXPECT_EQ(s.find('\n'), std::string::npos) << "an in-place redraw has no newline: " << s;
  EXPECT_EQ(s.front(), '\r');
  p.finish();
  EXPECT_EQ(out.str().back(), '\n');
}

TEST(Progress, UnfinishedLineIsEndedByTheDestructor) {
  std::ostringstream out;
  {
    Progress p("work", 10, "items", out, true);
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
    p.tick(4);
  }
  const std::string s = out.str();
  EXPECT_NE(s.find("4/10 items"), std::string::npos) << s;
  EXPECT_EQ(s.back(), '\n');
}

TEST(Progress, TickFromFourThreadsTotalsCorrectly) {
  std::ostringstream out;
  constexpr int kThreads = 4;
  constexpr int kTicks = 50000;
  Progress p("parallel", kThreads * kTicks, "frames", out, true);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&p] {
      for (int i = 0; i < kTicks; ++i) p.tick();
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(p.done(), static_cast<std::size_t>(kThreads * kTicks));
  p.finish();
  const std::string s = out.str();
  EXPECT_NE(s.find("parallel  200000/200000 frames"), std::string::npos) << s;
  EXPECT_EQ(s.back(), '\n');
}

TEST(Progress, ElapsedGrows) {
  std::ostringstream out;
  Progress p("t", 1, "frames", out, false);
  const double a = p.elapsed_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GE(p.elapsed_s() - a, 0.015);
}

}  // namespace
}  // namespace ctxmap::core
