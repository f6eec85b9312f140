#pragma once
// A match report: one self-contained HTML page (inline SVG charts, no script, nothing fetched) from a
// match record (MatchRecorder::Events plus what nomo-match adds): the score and the goals with their
// times and scorers, a possession timeline, the ball's heat map, each team's pass network, the shots,
// and per player the distance walked in play, falls, fouls and think-time percentiles.

#include <string>

#include <nlohmann/json.hpp>

namespace nomo::match {

std::string MatchReportHtml(const nlohmann::json& record);

}  // namespace nomo::match
