#include "soak/soak.h"

#include <gtest/gtest.h>

namespace nomo::sim {
namespace {

TEST(SoakTest, TwentyTwoRobotsFlailingForAMinuteStayFiniteAndInside) {
  SoakOptions o;
  o.config_dir = NOMO_CONFIG_DIR;
  o.game_seconds = 60.0;
  const SoakResult r = RunSoak(o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.robots_connected, 22);
  EXPECT_EQ(r.cycles, 3000);
  EXPECT_TRUE(r.finite);
  EXPECT_TRUE(r.inside_walls) << r.first_escape;
  // No stalled cycle: no agent went silent past the sync timeout, and none was dropped. (Counted by the
  // server rather than timed here: a cycle's wall time depends on what else the machine runs.)
  EXPECT_EQ(r.sync_stalls, 0);
  EXPECT_EQ(r.robots_at_end, r.robots_connected);
  // No memory growth once warm (ODE's step arena and the buffers reach their size in the first cycles).
  // (ODE keeps a step arena sized for the largest island so far: robots tangled into one island raise
  // the high-water mark, which heaptrack shows is not a leak: 5.6 kB leaked over a 40 s soak.)
#if !defined(__SANITIZE_ADDRESS__)
  // (Under AddressSanitizer freed memory sits in its quarantine, so RSS says nothing about leaks there;
  // the asan preset checks leaks itself at exit.)
  EXPECT_LT(r.rss_end_kb - r.rss_warm_kb, 24 * 1024);
#endif
  std::printf("soak: %lld cycles, %.1f cycles/s, mean %.2f ms, max %.1f ms, %lld sync stalls, RSS %ld -> %ld -> %ld kB\n",
              static_cast<long long>(r.cycles), r.cycles_per_s, r.mean_cycle_ms, r.max_cycle_ms, static_cast<long long>(r.sync_stalls), r.rss_start_kb,
              r.rss_warm_kb, r.rss_end_kb);
  std::printf("soak: deepest body %s\n", r.deepest.empty() ? "none below the ground plane" : r.deepest.c_str());
}

}  // namespace
}  // namespace nomo::sim
