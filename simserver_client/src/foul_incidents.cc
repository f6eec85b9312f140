#include "nomo/simserver_client/foul_incidents.h"

namespace nomo::wire {
namespace {

constexpr std::array<std::string_view, kFoulTypeCount> kNames = {
    "crowding", "touching", "illegal_defence", "illegal_attack", "incapable", "kick_off", "charging", "self_collision"};

// The fouls whose penalty is a removal, recorded in every cycle of it.
bool RecordedEveryCycle(int type) { return type == 4 || type == 6; }

}  // namespace

std::string_view FoulTypeName(int type) {
  return type >= 0 && type < kFoulTypeCount ? kNames[static_cast<std::size_t>(type)] : std::string_view("unknown");
}

bool FoulIncidents::Add(const Foul& foul, double game_time_s) {
  if (RecordedEveryCycle(foul.type)) {
    for (Open& o : open_) {
      FoulIncident& i = incidents_[o.incident];
      if (i.type == foul.type && i.side == foul.side && i.unum == foul.unum && game_time_s - o.last_record_s <= kRecordGapS &&
          game_time_s >= o.last_record_s) {
        ++i.records;
        o.last_record_s = game_time_s;
        return false;
      }
    }
  }
  incidents_.push_back(FoulIncident{game_time_s, foul.type, foul.side, foul.unum, 1});
  if (RecordedEveryCycle(foul.type)) open_.push_back(Open{incidents_.size() - 1, game_time_s});
  // Incidents whose records stopped are closed for good.
  std::erase_if(open_, [&](const Open& o) { return game_time_s - o.last_record_s > kRecordGapS; });
  return true;
}

std::array<std::array<int, kFoulTypeCount>, 2> FoulIncidents::Counts() const {
  std::array<std::array<int, kFoulTypeCount>, 2> n{};
  for (const FoulIncident& i : incidents_) {
    if (!i.side || i.type < 0 || i.type >= kFoulTypeCount) continue;
    ++n[*i.side == Side::kLeft ? 0 : 1][static_cast<std::size_t>(i.type)];
  }
  return n;
}

}  // namespace nomo::wire
