#include "nomo/core/joint_id.h"

namespace nomo {
namespace {

// Names are short (3-4 chars) and few; a linear scan is a handful of compares and allocation-free.
std::optional<JointId> Find(const std::array<std::string_view, kJointCount>& names, std::string_view name) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (names[i] == name) return static_cast<JointId>(i);
  }
  return std::nullopt;
}

}  // namespace

std::optional<JointId> JointFromPerceptorName(std::string_view name) { return Find(kJointPerceptorNames, name); }
std::optional<JointId> JointFromEffectorName(std::string_view name) { return Find(kJointEffectorNames, name); }

}  // namespace nomo
