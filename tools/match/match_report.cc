#include "match/match_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <vector>

namespace nomo::match {
namespace {

constexpr const char* kColor[2] = {"#2f6fde", "#d8322c"};
constexpr double kMarginM = 1.0;

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Fmt(const char* format, double v) {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string Clock(double t) {
  // To the tenth first, so that 59.96 s is 1:00.0 and not 0:60.0.
  const long tenths = std::lround(std::max(0.0, t) * 10.0);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld.%ld", tenths / 600, (tenths / 10) % 60, tenths % 10);
  return text;
}

int SideIndex(const nlohmann::json& side) { return side.is_string() && side.get<std::string>() == "right" ? 1 : 0; }

// Element i of a log row, or the fallback when the row is too short or holds something else: a record
// edited by hand or cut short still makes a page.
double Num(const nlohmann::json& row, std::size_t i, double fallback = 0.0) {
  return row.is_array() && i < row.size() && row[i].is_number() ? row[i].get<double>() : fallback;
}
int Int(const nlohmann::json& row, std::size_t i) { return static_cast<int>(Num(row, i)); }
int SideAt(const nlohmann::json& row, std::size_t i) { return row.is_array() && i < row.size() ? SideIndex(row[i]) : 0; }
// The side named by an object's "side" key (left when there is none).
int SideOf(const nlohmann::json& obj) { return obj.is_object() && obj.contains("side") ? SideIndex(obj["side"]) : 0; }

template <typename T>
T Get(const nlohmann::json& j, const char* key, T fallback) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return fallback;
  try {
    return j[key].get<T>();
  } catch (const nlohmann::json::exception&) {
    return fallback;
  }
}

const nlohmann::json& Array(const nlohmann::json& j, const char* key) {
  static const nlohmann::json empty = nlohmann::json::array();
  return j.is_object() && j.contains(key) && j[key].is_array() ? j[key] : empty;
}

// A field in SVG: world (x, y) -> pixels, x to the right, y up.
struct Field {
  double length = 30.0, width = 20.0, goal_width = 2.1;
  double px_per_m = 18.0;
  double W() const { return (length + 2 * kMarginM) * px_per_m; }
  double H() const { return (width + 2 * kMarginM) * px_per_m; }
  double X(double x) const { return (x + length / 2 + kMarginM) * px_per_m; }
  double Y(double y) const { return (width / 2 + kMarginM - y) * px_per_m; }

  std::string Open(const std::string& title) const {
    std::ostringstream o;
    o << "<svg class=\"field\" role=\"img\" viewBox=\"0 0 " << Fmt("%.0f", W()) << " " << Fmt("%.0f", H()) << "\" width=\"" << Fmt("%.0f", W())
      << "\" height=\"" << Fmt("%.0f", H()) << "\"><title>" << Escape(title) << "</title>";
    o << "<rect x=\"0\" y=\"0\" width=\"" << W() << "\" height=\"" << H() << "\" fill=\"#2e7d32\"/>";
    return o.str();
  }
  std::string Lines() const {
    std::ostringstream o;
    const double hx = length / 2, hy = width / 2, pw = 3.0, pl = 1.8;
    o << "<g fill=\"none\" stroke=\"#fff\" stroke-width=\"1.5\" opacity=\"0.8\">";
    o << "<rect x=\"" << X(-hx) << "\" y=\"" << Y(hy) << "\" width=\"" << length * px_per_m << "\" height=\"" << width * px_per_m << "\"/>";
    o << "<line x1=\"" << X(0) << "\" y1=\"" << Y(hy) << "\" x2=\"" << X(0) << "\" y2=\"" << Y(-hy) << "\"/>";
    o << "<circle cx=\"" << X(0) << "\" cy=\"" << Y(0) << "\" r=\"" << 2.0 * px_per_m << "\"/>";
    for (int s : {-1, 1}) {
      o << "<polyline points=\"" << X(s * hx) << "," << Y(pw) << " " << X(s * (hx - pl)) << "," << Y(pw) << " " << X(s * (hx - pl)) << ","
        << Y(-pw) << " " << X(s * hx) << "," << Y(-pw) << "\"/>";
      o << "<line x1=\"" << X(s * hx) << "\" y1=\"" << Y(goal_width / 2) << "\" x2=\"" << X(s * hx) << "\" y2=\"" << Y(-goal_width / 2)
        << "\" stroke=\"" << kColor[s < 0 ? 0 : 1] << "\" stroke-width=\"5\"/>";
    }
    o << "</g>";
    return o.str();
  }
};

// Who had the ball when: the side of the last player on it, at every sample of the ball in play.
std::vector<std::pair<double, int>> Possession(const nlohmann::json& record) {
  const nlohmann::json& touches = Array(record, "touch_log");
  std::vector<std::pair<double, int>> out;
  std::size_t k = 0;
  int holder = -1;
  for (const auto& b : Array(record, "ball_track")) {
    const double t = Num(b, 0);
    while (k < touches.size() && Num(touches[k], 0) <= t) holder = SideAt(touches[k++], 1);
    if (holder >= 0) out.emplace_back(t, holder);
  }
  return out;
}

std::string PossessionSection(const nlohmann::json& record, const std::array<std::string, 2>& teams) {
  const auto samples = Possession(record);
  std::ostringstream o;
  o << "<section id=\"possession\"><h2>Possession</h2>";
  if (samples.empty()) {
    o << "<p class=\"none\">No ball in play with a player on it.</p></section>";
    return o.str();
  }
  std::array<int, 2> total{0, 0};
  for (const auto& [t, s] : samples) ++total[static_cast<std::size_t>(s)];
  const double n = total[0] + total[1];
  o << "<p><span class=\"left\">" << Escape(teams[0]) << " " << Fmt("%.0f", 100.0 * total[0] / n) << " %</span> &middot; <span class=\"right\">"
    << Escape(teams[1]) << " " << Fmt("%.0f", 100.0 * total[1] / n) << " %</span> of the ball in play (the side of the last player on it)</p>";
  // 30-second buckets of game time, stacked left over right, goals marked.
  const double end = std::max(Get(record, "game_time_s", 0.0), samples.back().first);
  const double bucket = 30.0;
  const int buckets = std::max(1, static_cast<int>(std::ceil(end / bucket)));
  std::vector<std::array<int, 2>> counts(static_cast<std::size_t>(buckets), {0, 0});
  for (const auto& [t, s] : samples) ++counts[static_cast<std::size_t>(std::min(buckets - 1, static_cast<int>(t / bucket)))][static_cast<std::size_t>(s)];
  const double w = 900, h = 120, bw = w / buckets;
  o << "<svg class=\"timeline\" role=\"img\" viewBox=\"0 0 " << w << " " << h + 20 << "\" width=\"" << w << "\" height=\"" << h + 20
    << "\"><title>possession per 30 s of game time</title>";
  for (int i = 0; i < buckets; ++i) {
    const auto& c = counts[static_cast<std::size_t>(i)];
    const int m = c[0] + c[1];
    if (m == 0) continue;
    const double hl = h * c[0] / m;
    o << "<rect x=\"" << i * bw + 1 << "\" y=\"0\" width=\"" << bw - 2 << "\" height=\"" << hl << "\" fill=\"" << kColor[0] << "\"><title>"
      << Clock(i * bucket) << "-" << Clock((i + 1) * bucket) << ": " << Fmt("%.0f", 100.0 * c[0] / m) << " % " << Escape(teams[0]) << "</title></rect>";
    o << "<rect x=\"" << i * bw + 1 << "\" y=\"" << hl << "\" width=\"" << bw - 2 << "\" height=\"" << h - hl << "\" fill=\"" << kColor[1] << "\"/>";
  }
  for (const auto& g : Array(record, "goals")) {
    const double x = w * Get(g, "time", 0.0) / (buckets * bucket);
    o << "<line x1=\"" << x << "\" y1=\"0\" x2=\"" << x << "\" y2=\"" << h << "\" stroke=\"#fff\" stroke-width=\"2\"/><text x=\"" << x + 3
      << "\" y=\"" << h + 15 << "\" fill=\"#fff\" font-size=\"12\">goal " << Clock(Get(g, "time", 0.0)) << "</text>";
  }
  o << "</svg></section>";
  return o.str();
}

std::string HeatMapSection(const nlohmann::json& record, const Field& f) {
  std::ostringstream o;
  o << "<section id=\"heatmap\"><h2>Where the ball was</h2>";
  const nlohmann::json& track = Array(record, "ball_track");
  if (track.empty()) {
    o << "<p class=\"none\">No ball in play.</p>" << f.Open("the ball in play, per square metre") << f.Lines() << "</svg></section>";
    return o.str();
  }
  const int nx = static_cast<int>(std::ceil(f.length)), ny = static_cast<int>(std::ceil(f.width));
  std::vector<int> cells(static_cast<std::size_t>(nx * ny), 0);
  for (const auto& b : track) {
    const int i = std::clamp(static_cast<int>(std::floor(Num(b, 1) + f.length / 2)), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(std::floor(Num(b, 2) + f.width / 2)), 0, ny - 1);
    ++cells[static_cast<std::size_t>(j * nx + i)];
  }
  const int most = *std::max_element(cells.begin(), cells.end());
  o << f.Open("the ball in play, per square metre");
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int c = cells[static_cast<std::size_t>(j * nx + i)];
      if (c == 0) continue;
      const double v = static_cast<double>(c) / most;
      // From yellow (rare) to red (often).
      const int g = static_cast<int>(230 * (1.0 - v));
      o << "<rect class=\"heat\" x=\"" << f.X(i - f.length / 2) << "\" y=\"" << f.Y(j + 1 - f.width / 2) << "\" width=\"" << f.px_per_m
        << "\" height=\"" << f.px_per_m << "\" fill=\"rgb(255," << g << ",0)\" opacity=\"" << Fmt("%.2f", 0.25 + 0.7 * v) << "\"><title>"
        << c << " samples</title></rect>";
    }
  }
  o << f.Lines() << "</svg></section>";
  return o.str();
}

std::string PassNetworkSection(const nlohmann::json& record, const Field& f, const std::array<std::string, 2>& teams) {
  std::ostringstream o;
  o << "<section id=\"passes\"><h2>Pass networks</h2><div class=\"pair\">";
  for (int side = 0; side < 2; ++side) {
    // Each player at the mean spot of his touches, sized by their number; a line per pair that
    // passed, as thick as their passes.
    std::map<int, std::array<double, 3>> spots;  // unum -> sum x, sum y, touches
    for (const auto& t : Array(record, "touch_log")) {
      if (SideAt(t, 1) != side) continue;
      auto& s = spots[Int(t, 2)];
      s[0] += Num(t, 3);
      s[1] += Num(t, 4);
      s[2] += 1;
    }
    std::map<std::pair<int, int>, int> links;
    int passes = 0;
    for (const auto& p : Array(record, "pass_log")) {
      if (SideAt(p, 1) != side) continue;
      ++passes;
      ++links[std::minmax(Int(p, 2), Int(p, 3))];
    }
    o << "<figure>" << f.Open(teams[static_cast<std::size_t>(side)] + ": passes") << f.Lines();
    for (const auto& [pair, n] : links) {
      if (!spots.count(pair.first) || !spots.count(pair.second)) continue;
      const auto& a = spots[pair.first];
      const auto& b = spots[pair.second];
      o << "<line class=\"pass\" x1=\"" << f.X(a[0] / a[2]) << "\" y1=\"" << f.Y(a[1] / a[2]) << "\" x2=\"" << f.X(b[0] / b[2]) << "\" y2=\""
        << f.Y(b[1] / b[2]) << "\" stroke=\"#fff\" stroke-width=\"" << 1 + 2 * n << "\" opacity=\"0.8\"><title>" << pair.first << " - "
        << pair.second << ": " << n << " pass" << (n == 1 ? "" : "es") << "</title></line>";
    }
    for (const auto& [unum, s] : spots) {
      o << "<g class=\"player\"><circle cx=\"" << f.X(s[0] / s[2]) << "\" cy=\"" << f.Y(s[1] / s[2]) << "\" r=\"" << 6 + std::sqrt(s[2]) * 2
        << "\" fill=\"" << kColor[side] << "\" stroke=\"#fff\"><title>" << unum << ": " << static_cast<int>(s[2])
        << " touches</title></circle><text x=\"" << f.X(s[0] / s[2]) << "\" y=\"" << f.Y(s[1] / s[2]) + 4
        << "\" text-anchor=\"middle\" font-size=\"11\" fill=\"#fff\">" << unum << "</text></g>";
    }
    o << "</svg><figcaption><span class=\"" << (side == 0 ? "left" : "right") << "\">" << Escape(teams[static_cast<std::size_t>(side)])
      << "</span>: " << passes << " pass" << (passes == 1 ? "" : "es") << "</figcaption></figure>";
  }
  o << "</div></section>";
  return o.str();
}

std::string ShotsSection(const nlohmann::json& record, const Field& f, const std::array<std::string, 2>& teams) {
  std::ostringstream o;
  const nlohmann::json& shots = Array(record, "shot_log");
  std::array<int, 2> n{0, 0};
  for (const auto& s : shots) ++n[static_cast<std::size_t>(SideAt(s, 1))];
  o << "<section id=\"shots\"><h2>Shots</h2><p><span class=\"left\">" << Escape(teams[0]) << " " << n[0] << "</span> &middot; <span class=\"right\">"
    << Escape(teams[1]) << " " << n[1] << "</span></p>" << f.Open("shots: where the shooter touched the ball") << f.Lines();
  for (const auto& s : shots) {
    const int side = SideAt(s, 1);
    const double x = f.X(Num(s, 3)), y = f.Y(Num(s, 4));
    const double gx = f.X(side == 0 ? f.length / 2 : -f.length / 2);
    o << "<line x1=\"" << x << "\" y1=\"" << y << "\" x2=\"" << gx << "\" y2=\"" << f.Y(0) << "\" stroke=\"" << kColor[side]
      << "\" stroke-dasharray=\"4 3\" opacity=\"0.7\"/><circle class=\"shot\" cx=\"" << x << "\" cy=\"" << y << "\" r=\"6\" fill=\"" << kColor[side]
      << "\" stroke=\"#fff\"><title>" << Clock(Num(s, 0)) << " #" << Int(s, 2) << "</title></circle>";
  }
  o << "</svg></section>";
  return o.str();
}

std::string PlayersSection(const nlohmann::json& record, const std::array<std::string, 2>& teams) {
  // Fouls per player, think times per agent.
  std::map<std::pair<int, int>, int> fouls;
  for (const auto& fl : Array(record, "fouls")) {
    if (Get<std::string>(fl, "side", "").empty()) continue;  // a foul without a player
    ++fouls[{SideOf(fl), Get(fl, "unum", 0)}];
  }
  std::map<std::pair<int, int>, nlohmann::json> stats;
  for (const auto& a : Array(record, "agents")) {
    if (a.is_object() && a.contains("stats")) stats[{SideOf(a), Get(a, "unum", 0)}] = a["stats"];
  }
  std::ostringstream o;
  o << "<section id=\"players\"><h2>Players</h2><table><thead><tr><th>team</th><th>#</th><th>type</th><th>walked in play (m)</th>"
       "<th>falls</th><th>after a contact</th><th>fouls</th><th>think p50 (ms)</th><th>think p99 (ms)</th><th>think max (ms)</th></tr></thead><tbody>";
  for (const auto& p : Array(record, "players")) {
    const int side = SideOf(p);
    const int unum = Get(p, "unum", 0);
    o << "<tr class=\"" << (side == 0 ? "left" : "right") << "\"><td>" << Escape(teams[static_cast<std::size_t>(side)]) << "</td><td>" << unum
      << "</td><td>" << Get(p, "type", 0) << "</td><td>" << Fmt("%.1f", Get(p, "walked_m", 0.0)) << "</td><td>" << Get(p, "falls", 0)
      << "</td><td>" << Get(p, "falls_after_contact", 0) << "</td><td>" << fouls[{side, unum}] << "</td>";
    const auto st = stats.find({side, unum});
    if (st != stats.end() && st->second.is_object() && st->second.contains("think_ms")) {
      const auto& t = st->second["think_ms"];
      o << "<td>" << Fmt("%.3f", Get(t, "p50", 0.0)) << "</td><td>" << Fmt("%.3f", Get(t, "p99", 0.0)) << "</td><td>"
        << Fmt("%.2f", Get(t, "max", 0.0)) << "</td>";
    } else {
      o << "<td colspan=\"3\" class=\"none\">not recorded</td>";
    }
    o << "</tr>";
  }
  o << "</tbody></table></section>";
  return o.str();
}

}  // namespace

std::string MatchReportHtml(const nlohmann::json& given) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  const nlohmann::json& record = given.is_object() ? given : kEmpty;
  const std::array<std::string, 2> teams{Get<std::string>(record.value("teams", nlohmann::json::object()), "left", "left"),
                                         Get<std::string>(record.value("teams", nlohmann::json::object()), "right", "right")};
  const nlohmann::json score = record.value("score", nlohmann::json::object());
  const int left = Get(score, "left", 0), right = Get(score, "right", 0);
  Field field;
  std::ostringstream o;
  o << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << Escape(teams[0]) << " " << left << ":" << right << " "
    << Escape(teams[1]) << " - match report</title><style>"
       "body{margin:0;padding:16px 24px;background:#10161c;color:#e9eef2;font:14px/1.4 system-ui,sans-serif}"
       "h1{font-size:26px;margin:0 0 4px}h2{font-size:18px;margin:24px 0 8px;border-bottom:1px solid #33424f}"
       ".left{color:#6f9cf0}.right{color:#f07a74}.none{color:#8393a1}"
       "table{border-collapse:collapse}td,th{padding:3px 10px;border-bottom:1px solid #26323d;text-align:right}th{color:#9fb0bf}"
       "td:first-child,th:first-child{text-align:left}.pair{display:flex;flex-wrap:wrap;gap:16px}figure{margin:0}"
       "svg{max-width:100%;height:auto}</style></head><body>";
  o << "<header><h1 id=\"score\"><span class=\"left\">" << Escape(teams[0]) << "</span> " << left << " : " << right << " <span class=\"right\">"
    << Escape(teams[1]) << "</span></h1><p>" << Clock(Get(record, "game_time_s", 0.0)) << " of game time"
    << (record.contains("complete") ? (Get(record, "complete", false) ? ", complete" : ", not complete") : std::string())
    << (record.contains("monitor_log") ? ", from " + Escape(Get<std::string>(record, "monitor_log", "")) : std::string()) << "</p></header>";

  o << "<section id=\"goals\"><h2>Goals</h2>";
  const nlohmann::json& goals = Array(record, "goals");
  if (goals.empty()) {
    o << "<p class=\"none\">No goal.</p>";
  } else {
    o << "<table><thead><tr><th>time</th><th>for</th><th>scorer (last touch)</th></tr></thead><tbody>";
    for (const auto& g : goals) {
      const int side = SideOf(g);
      std::string scorer = "unknown";
      if (g.contains("last_touch")) {
        scorer = "#";
        scorer += std::to_string(Get(g["last_touch"], "unum", 0));
        if (Get(g, "own_goal", false)) {
          scorer += " (own goal, ";
          scorer += Escape(teams[static_cast<std::size_t>(1 - side)]);
          scorer += ")";
        }
      }
      o << "<tr class=\"goal\"><td>" << Clock(Get(g, "time", 0.0)) << "</td><td class=\"" << (side == 0 ? "left" : "right") << "\">"
        << Escape(teams[static_cast<std::size_t>(side)]) << "</td><td>" << scorer << "</td></tr>";
    }
    o << "</tbody></table>";
  }
  o << "</section>";
  o << PossessionSection(record, teams) << HeatMapSection(record, field) << PassNetworkSection(record, field, teams)
    << ShotsSection(record, field, teams) << PlayersSection(record, teams);

  o << "<section id=\"fouls\"><h2>Fouls</h2>";
  const nlohmann::json& fouls = Array(record, "fouls");
  if (fouls.empty()) {
    o << "<p class=\"none\">No foul.</p>";
  } else {
    o << "<table><thead><tr><th>time</th><th>team</th><th>#</th><th>foul</th></tr></thead><tbody>";
    for (const auto& fl : fouls) {
      const std::string side = Get<std::string>(fl, "side", "");
      o << "<tr><td>" << Clock(Get(fl, "time", 0.0)) << "</td><td class=\"" << Escape(side) << "\">"
        << (side.empty() ? std::string("-") : Escape(teams[static_cast<std::size_t>(SideOf(fl))])) << "</td><td>" << Get(fl, "unum", 0)
        << "</td><td>" << Escape(Get<std::string>(fl, "type", "")) << "</td></tr>";
    }
    o << "</tbody></table>";
  }
  o << "</section></body></html>\n";
  return o.str();
}

}  // namespace nomo::match
