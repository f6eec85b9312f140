#pragma once
// Foul records from a monitor stream, counted as incidents. rcssserver3d appends a record in every
// cycle a removal lasts: a charging or incapable foul is 25 cycles held in the air and the move
// off the field, 26 identical records for one incident; touching, illegal defence and
// self-collision give one record each (reference 4h). The same holds for nomo-sim.

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "nomo/core/foul_type.h"
#include "nomo/core/game_state.h"
#include "nomo/simserver_client/monitor_scene.h"

namespace nomo::wire {

// The record's TYPE as a name (nomo::kFoulTypeNames); "unknown" outside 0..7.
std::string_view FoulTypeName(int type);

struct FoulIncident {
  double game_time_s = 0.0;  // of its first record
  int type = 0;
  std::optional<Side> side;
  int unum = 0;
  int records = 0;
};

class FoulIncidents {
 public:
  // Records of one removal arrive a cycle apart; a gap longer than this starts a new incident
  // (a monitor message every 2 cycles, and a monitor may miss some of them).
  static constexpr double kRecordGapS = 0.1;

  // Adds one record seen at `game_time_s`; true when it starts a new incident.
  bool Add(const Foul& foul, double game_time_s);
  const std::vector<FoulIncident>& incidents() const { return incidents_; }
  // Incidents per side (0 left, 1 right) and type.
  std::array<std::array<int, nomo::kFoulTypeCount>, 2> Counts() const;

 private:
  struct Open {
    std::size_t incident = 0;
    double last_record_s = 0.0;
  };
  std::vector<FoulIncident> incidents_;
  std::vector<Open> open_;
};

}  // namespace nomo::wire
