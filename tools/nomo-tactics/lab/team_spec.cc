#include "lab/team_spec.h"

#include <filesystem>

#include "nomo/field2d/model.h"
#include "nomo/strategy/player.h"

namespace nomo::tactics {
namespace fs = std::filesystem;

namespace {

bool BuiltIn(const std::string& name, strategy::StrategyKind& kind) {
  if (name == "nomo" || name == "play") {
    kind = strategy::StrategyKind::kPlay;
  } else if (name == "simple") {
    kind = strategy::StrategyKind::kSimple;
  } else if (name == "chase") {
    kind = strategy::StrategyKind::kChase;
  } else {
    return false;
  }
  return true;
}

}  // namespace

Result<std::string> TeamFileOf(const std::string& name, const std::string& config_dir) {
  strategy::StrategyKind kind;
  if (BuiltIn(name, kind)) return config_dir + "/team.toml";
  std::error_code ec;
  if (fs::is_directory(name, ec)) {
    const std::string file = (fs::path(name) / "team.toml").string();
    if (!fs::is_regular_file(file, ec)) return Error{"team " + name + ": a team folder needs a team.toml (" + file + " is missing)"};
    return file;
  }
  if (fs::is_regular_file(name, ec)) return name;
  return Error{"team " + name + ": neither nomo, simple, chase, a team folder nor a team.toml file"};
}

Result<TeamSpec> LoadTeam(const std::string& name, const std::string& config_dir, const FieldGeometry& field) {
  auto file = TeamFileOf(name, config_dir);
  if (!file) return file.error();
  TeamSpec spec;
  spec.label = name;
  spec.team_file = *file;
  auto team = strategy::LoadTeamConfig(*file);
  if (!team) return Error{"team " + name + ": " + team.error().message};
  spec.team = *team;
  strategy::StrategyKind kind;
  if (BuiltIn(name, kind)) {
    spec.kind = kind;
  } else {
    auto k = strategy::ParseStrategy(spec.team.strategy);
    if (!k) return Error{"team " + name + ": " + k.error().message};
    spec.kind = *k;
  }
  // Formations and set plays from the team's folder where it has them, else the config's.
  const fs::path own = fs::path(*file).parent_path();
  std::error_code ec;
  const std::string formations_dir = fs::is_directory(own / "formations", ec) ? (own / "formations").string() : config_dir + "/formations";
  const std::string setplays = fs::is_regular_file(own / "setplays.toml", ec) ? (own / "setplays.toml").string() : config_dir + "/setplays.toml";
  auto formations = strategy::LoadFormationSet(formations_dir, field);
  if (!formations) return Error{"team " + name + ": " + formations.error().message};
  auto plays = strategy::LoadSetPlays(setplays);
  if (!plays) return Error{"team " + name + ": " + plays.error().message};
  auto model = field2d::LoadField2dModel(config_dir + "/field2d.toml");
  if (!model) return model.error();
  spec.data = strategy::TeamData{*formations, *plays, *model};
  return spec;
}

}  // namespace nomo::tactics
