#include "nomo/simserver_client/foul_incidents.h"

namespace nomo::wire {
namespace {

bool RecordedEveryCycle(int type) {
  const auto t = FoulTypeFromIndex(type);
  return t && nomo::RecordedEveryCycle(*t);
}

}  // namespace

std::string_view FoulTypeName(int type) {
  const auto t = FoulTypeFromIndex(type);
  return t ? ToString(*t) : std::string_view("unknown");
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

std::array<std::array<int, nomo::kFoulTypeCount>, 2> FoulIncidents::Counts() const {
  std::array<std::array<int, nomo::kFoulTypeCount>, 2> n{};
  for (const FoulIncident& i : incidents_) {
    if (!i.side || i.type < 0 || i.type >= kFoulTypeCount) continue;
    ++n[*i.side == Side::kLeft ? 0 : 1][static_cast<std::size_t>(i.type)];
  }
  return n;
}

}  // namespace nomo::wire
