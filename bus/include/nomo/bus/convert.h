#pragma once
// Between the bus's messages and the project's plain data (core's WorldState, Intent, TeamPlan).

#include <string_view>

#include "nomo/bus/messages.pb.h"
#include "nomo/core/intent.h"
#include "nomo/core/coach_plan.h"
#include "nomo/core/world_state.h"

namespace nomo::bus {

const char* IntentName(Intent::Kind kind);  // "stand", "goto", "dribble", "kick", "walk"

// One agent's belief message (the header is the publisher's to fill), written over `out` so that a
// message kept from cycle to cycle reuses its storage.
void FillBelief(const WorldState& w, const Intent& intent, std::string_view team, int robot_type, std::string_view role,
                bool follows_plan, AgentBelief& out);
AgentBelief MakeBelief(const WorldState& w, const Intent& intent, std::string_view team, int robot_type, std::string_view role,
                       bool follows_plan);

// The belief back as a world state seen from that agent (its team-mates' own poses are not in it).
WorldState BeliefToWorld(const AgentBelief& b);

nomo::CoachPlan PlanFromMessage(const bus::TeamPlan& m);
bus::TeamPlan PlanToMessage(const nomo::CoachPlan& p, std::string_view team);

}  // namespace nomo::bus
