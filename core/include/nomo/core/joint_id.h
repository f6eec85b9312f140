#pragma once
// The NAO's hinge joints by identity, with their wire names. Perceptor names (`HJ (n llj3)`) and
// effector names (`(lle3 v)`) differ only in j -> e (reference section 4b). The toe joints lj7 exist
// on robot type 4 only.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace nomo {

enum class JointId : std::uint8_t {
  kHeadYaw,       // hj1
  kHeadPitch,     // hj2
  kLShoulderPitch, kLShoulderRoll, kLElbowYaw, kLElbowRoll,   // laj1..laj4
  kRShoulderPitch, kRShoulderRoll, kRElbowYaw, kRElbowRoll,   // raj1..raj4
  kLHipYawPitch, kLHipRoll, kLHipPitch, kLKneePitch, kLAnklePitch, kLAnkleRoll, kLToePitch,  // llj1..llj7
  kRHipYawPitch, kRHipRoll, kRHipPitch, kRKneePitch, kRAnklePitch, kRAnkleRoll, kRToePitch,  // rlj1..rlj7
};

inline constexpr std::size_t kJointCount = 24;

inline constexpr std::array<std::string_view, kJointCount> kJointPerceptorNames = {
    "hj1",  "hj2",  "laj1", "laj2", "laj3", "laj4", "raj1", "raj2", "raj3", "raj4", "llj1", "llj2",
    "llj3", "llj4", "llj5", "llj6", "llj7", "rlj1", "rlj2", "rlj3", "rlj4", "rlj5", "rlj6", "rlj7"};

inline constexpr std::array<std::string_view, kJointCount> kJointEffectorNames = {
    "he1",  "he2",  "lae1", "lae2", "lae3", "lae4", "rae1", "rae2", "rae3", "rae4", "lle1", "lle2",
    "lle3", "lle4", "lle5", "lle6", "lle7", "rle1", "rle2", "rle3", "rle4", "rle5", "rle6", "rle7"};

constexpr std::size_t Index(JointId id) { return static_cast<std::size_t>(id); }
constexpr std::string_view PerceptorName(JointId id) { return kJointPerceptorNames[Index(id)]; }
constexpr std::string_view EffectorName(JointId id) { return kJointEffectorNames[Index(id)]; }
constexpr bool IsToeJoint(JointId id) { return id == JointId::kLToePitch || id == JointId::kRToePitch; }

// Lookup by wire name; nullopt for names that are not NAO hinge joints.
std::optional<JointId> JointFromPerceptorName(std::string_view name);
std::optional<JointId> JointFromEffectorName(std::string_view name);

// A value per joint with a flag for which joints are present (22 or 24 depending on the type).
template <typename T>
struct PerJoint {
  std::array<T, kJointCount> value{};
  std::array<bool, kJointCount> present{};

  void Set(JointId id, T v) {
    value[Index(id)] = v;
    present[Index(id)] = true;
  }
  bool Has(JointId id) const { return present[Index(id)]; }
  const T& operator[](JointId id) const { return value[Index(id)]; }
  std::size_t Count() const {
    std::size_t n = 0;
    for (bool p : present) n += p ? 1 : 0;
    return n;
  }
};

}  // namespace nomo
