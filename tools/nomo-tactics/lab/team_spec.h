#pragma once
// A team for the tactics lab, as data: a built-in name (nomo, simple, chase: the project's config
// team with that strategy), a folder holding team.toml (and, where it has them, formations/ and
// setplays.toml), or a team.toml file (its folder's formations/ and setplays.toml where present).
// What a team does not bring comes from the lab's config folder, so a tactic is a file and an A/B
// test needs no rebuild.

#include <string>

#include "nomo/core/error.h"
#include "nomo/core/field.h"
#include "nomo/strategy/decision.h"
#include "nomo/strategy/team_config.h"
#include "nomo/strategy/team_play.h"

namespace nomo::tactics {

struct TeamSpec {
  std::string label;      // what the user named it (for tables)
  std::string team_file;  // the team.toml it was read from
  strategy::StrategyKind kind = strategy::StrategyKind::kPlay;
  strategy::TeamConfig team;
  strategy::TeamData data;  // formations, set plays, the 2D model (always the lab config's field2d.toml)
};

// `config_dir`: the lab's config folder (field2d.toml, and the fall-backs).
Result<TeamSpec> LoadTeam(const std::string& name, const std::string& config_dir, const FieldGeometry& field);

// The team file of `name` (what LoadTeam would read), for the tuner.
Result<std::string> TeamFileOf(const std::string& name, const std::string& config_dir);

}  // namespace nomo::tactics
