#include "nomo/simserver_client/foul_incidents.h"

#include <gtest/gtest.h>

namespace nomo::wire {
namespace {

TEST(FoulIncidentsTest, TwentySixRecordsOfOneRemovalAreOneIncident) {
  FoulIncidents f;
  int index = 1;
  // A charging removal of right 9 and, overlapping it, an incapable one of left 4; the monitor sees
  // the records in messages every 2 cycles.
  int started = 0;
  for (int k = 0; k < 26; ++k) {
    const double t = 100.0 + 0.04 * (k / 2);
    started += f.Add(Foul{index++, 6, Side::kRight, 9}, t);
    if (k >= 10) started += f.Add(Foul{index++, 4, Side::kLeft, 4}, t);
  }
  EXPECT_EQ(started, 2);
  ASSERT_EQ(f.incidents().size(), 2u);
  EXPECT_EQ(f.incidents()[0].records, 26);
  EXPECT_EQ(f.incidents()[1].records, 16);
  const auto counts = f.Counts();
  EXPECT_EQ(counts[1][6], 1);
  EXPECT_EQ(counts[0][4], 1);
  // The same player charging again a second later is a second incident.
  EXPECT_TRUE(f.Add(Foul{index++, 6, Side::kRight, 9}, 101.5));
  EXPECT_EQ(f.Counts()[1][6], 2);
}

TEST(FoulIncidentsTest, OneRecordFoulsAreOneIncidentEach) {
  FoulIncidents f;
  // Touching gives one record per incident, even for the same player in consecutive cycles.
  EXPECT_TRUE(f.Add(Foul{1, 1, Side::kLeft, 3}, 50.00));
  EXPECT_TRUE(f.Add(Foul{2, 1, Side::kLeft, 3}, 50.02));
  EXPECT_TRUE(f.Add(Foul{3, 7, Side::kRight, 2}, 50.02));
  EXPECT_EQ(f.Counts()[0][1], 2);
  EXPECT_EQ(f.Counts()[1][7], 1);
  EXPECT_EQ(FoulTypeName(6), "charging");
  EXPECT_EQ(FoulTypeName(9), "unknown");
}

}  // namespace
}  // namespace nomo::wire
