// The model choices a ship file or a case makes by name ("model": "mmg", "inflow":
// "actuator_disk", "integrator": "rk4"), as enums: the names are read and written at the
// edges (io/ship_file.h, io/case_file.h, the program's flags), and the models compare enums.
// Each enum's names are in the order of its values; name_of and enum_from_name convert, and
// io/json_reader.h's choice_of reads one from a file with the names in its message.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace dissel {

// forces.rudder.model: the spec's blocking rudder ([BK3]-[BK4], [10]-[12]), the paper's
// empirical low-aspect lift, or the MMG standard rudder.
enum class RudderModel { kBlocking, kLowAspectLift, kMmg };
// forces.rudder.inflow: u_R = k_s u, or momentum theory from the propeller's thrust loading.
enum class RudderInflow { kSlipstream, kActuatorDisk };
// forces.rudder.normal_force_slope (blocking rudder): the flat plate's 1 per rad, or
// Helmbold's slope of the blade's aspect ratio.
enum class NormalForceSlope { kFlatPlate, kAspectRatio };
// forces.rudder.inflow_angle: the blade's own lateral velocity, or that less the flow leaving
// the potential-flow hull's stern profile.
enum class RudderInflowAngle { kGeometric, kHullFlow };
// forces.hydrostatics.model: body-exact from the hull mesh, or linear from declared GM.
enum class HydrostaticsModel { kMesh, kLinear };
// forces.radiation_damping.model.
enum class RadiationDampingModel { kFroudeKrylov, kNone };
// The time integrator: fixed-step RK4, or adaptive Dormand-Prince 5(4).
enum class Integrator { kRk4, kDopri5 };

template <class E>
struct EnumNames;
template <>
struct EnumNames<RudderModel> {
  static constexpr std::array<const char*, 3> names{"blocking", "low_aspect_lift", "mmg"};
};
template <>
struct EnumNames<RudderInflow> {
  static constexpr std::array<const char*, 2> names{"slipstream", "actuator_disk"};
};
template <>
struct EnumNames<NormalForceSlope> {
  static constexpr std::array<const char*, 2> names{"flat_plate", "aspect_ratio"};
};
template <>
struct EnumNames<RudderInflowAngle> {
  static constexpr std::array<const char*, 2> names{"geometric", "hull_flow"};
};
template <>
struct EnumNames<HydrostaticsModel> {
  static constexpr std::array<const char*, 2> names{"mesh", "linear"};
};
template <>
struct EnumNames<RadiationDampingModel> {
  static constexpr std::array<const char*, 2> names{"froude_krylov", "none"};
};
template <>
struct EnumNames<Integrator> {
  static constexpr std::array<const char*, 2> names{"rk4", "dopri5"};
};

// The name a file uses for the choice.
template <class E>
std::string name_of(E e) {
  return std::string(EnumNames<E>::names.at(static_cast<std::size_t>(e)));
}

// The choice of that name; nullopt for a name that is none of them.
template <class E>
std::optional<E> enum_from_name(std::string_view name) {
  for (std::size_t i = 0; i < EnumNames<E>::names.size(); ++i)
    if (name == EnumNames<E>::names[i]) return static_cast<E>(i);
  return std::nullopt;
}

}  // namespace dissel
