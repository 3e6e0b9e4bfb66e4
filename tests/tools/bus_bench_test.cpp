// The bench's statistics and its reading of ddsperf output.

#include "bus_bench.hpp"

#include <gtest/gtest.h>

#include "subprocess.hpp"

namespace cooperrisk::tools {
namespace {

TEST(Percentile, NearestRankOnHandComputedCases) {
  EXPECT_EQ(percentile({}, 0.5), 0.0);
  EXPECT_EQ(percentile({7}, 0.99), 7.0);
  // 1..100: p50 = 50, p99 = 99, p100 = 100 (nearest rank).
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  EXPECT_EQ(percentile(v, 0.50), 50.0);
  EXPECT_EQ(percentile(v, 0.99), 99.0);
  EXPECT_EQ(percentile(v, 1.0), 100.0);
  EXPECT_EQ(percentile(v, 0.0), 1.0);
  const auto s = summarize(v, 3);
  EXPECT_EQ(s.samples, 100U);
  EXPECT_EQ(s.lost, 3U);
  EXPECT_DOUBLE_EQ(s.mean_us, 50.5);
}

TEST(DdsperfOutput, ParsesASummaryLine) {
  const auto l = parse_ddsperf_line(
      "[10678] 2.000  vm:10679 size 1024 mean 16.722us min 11.091us 50% 16.105us 90% 17.989us "
      "99% 30.137us max 1220.753us cnt 29725");
  ASSERT_TRUE(l.has_value());
  EXPECT_EQ(l->size, 1024U);
  EXPECT_DOUBLE_EQ(l->p50_us, 16.105);
  EXPECT_DOUBLE_EQ(l->p99_us, 30.137);
  EXPECT_EQ(l->count, 29725U);
}

TEST(DdsperfOutput, IgnoresOtherLines) {
  EXPECT_FALSE(parse_ddsperf_line("[10678] participant vm:10679: new"));
  EXPECT_FALSE(parse_ddsperf_line("[10678] 2.000  rss:7.7MB vcsw:28718 ivcsw:1153 recvUC:14%+40%"));
  EXPECT_FALSE(parse_ddsperf_line("size 1024 50% garbage 99% 3us"));
}

TEST(Subprocess, ReportsExitCodeAndCapturesStdout) {
  Subprocess p({"sh", "-c", "echo hello; exit 3"}, {.extra_env = {}, .capture_stdout = true, .discard_output = false});
  EXPECT_EQ(p.wait_for(std::chrono::seconds(10)), 3);
  EXPECT_EQ(p.read_all_stdout(), "hello\n");
}

TEST(Subprocess, TerminatesALongRunningChild) {
  Subprocess p({"sleep", "60"}, {});
  EXPECT_FALSE(p.wait_for(std::chrono::milliseconds(0)).has_value());
  EXPECT_EQ(p.terminate(), 128 + 15);
}

TEST(Subprocess, MissingProgramIsAClearError) {
  try {
    Subprocess p({"/nonexistent/program"}, {});
    // posix_spawnp may report the failure as exit code 127 instead of throwing.
    EXPECT_EQ(p.wait_for(std::chrono::seconds(10)), 127);
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/program"), std::string::npos);
  }
}

}  // namespace
}  // namespace cooperrisk::tools
