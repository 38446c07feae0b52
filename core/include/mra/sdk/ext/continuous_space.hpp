// The SDK's side of mra.continuous_space/1 (abi/ext/continuous_space.h): what a domain class
// provides, and the C table DomainBinding hands out for it. A class T offers the extension by
// having all of
//   const mra::sdk::ContinuousSpace& continuous_space() const;
//   void state_to_point(const int32_t* state, double* point) const;
//   bool point_valid(const double* point) const;
//   bool motion_valid(const double* from, const double* to) const;
//   double motion_cost(const double* from, const double* to) const;
//   mra::sdk::ContinuousGoal continuous_goal() const;
//   double goal_distance(const double* point) const;
//   bool sample_goal(uint64_t draw, double* point) const;  // false: this draw gave none
#pragma once

#include <mra/abi/ext/continuous_space.h>
#include <mra/sdk/config.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace mra::sdk {

// A domain's continuous space: per dimension its bounds and whether it wraps, and how
// motion_valid checks a segment (0: exactly).
struct ContinuousSpace {
  std::vector<double> lower, upper;
  std::vector<uint8_t> wraps;
  double motion_resolution = 0.0;
};

// The current problem's goal in that space.
struct ContinuousGoal {
  uint32_t kind = MRA_CONTINUOUS_GOAL_STATE;
  std::vector<double> point;  // the goal (STATE) or one point of the region (REGION)
  double tolerance = 0.0;     // REGION: goal_distance(q) <= tolerance
};

namespace ext {

template <class T, class = void>
struct has_continuous_space : std::false_type {};
template <class T>
struct has_continuous_space<T, std::void_t<decltype(std::declval<const T&>().continuous_space())>>
    : std::true_type {};

// `Access` is DomainBinding<T>::Access (sdk/domain.hpp): call() runs a body on the instance's
// T with NULL arguments refused and exceptions turned into a status and last_error; fail()
// sets last_error and returns a status.
template <class T, class Access>
struct ContinuousSpaceBinding {
  static const void* find(const char* id) {
    if constexpr (has_continuous_space<T>::value) {
      static const mra_continuous_space_extension table = {sizeof(mra_continuous_space_extension),
                                                           &get_info,
                                                           &state_to_point,
                                                           &point_valid,
                                                           &motion_valid,
                                                           &motion_cost,
                                                           &get_goal,
                                                           &goal_distance,
                                                           &sample_goal};
      if (std::strcmp(id, MRA_EXTENSION_CONTINUOUS_SPACE) == 0) return &table;
    }
    (void)id;
    return nullptr;
  }

 private:
  static mra_status get_info(const mra_domain* self, mra_continuous_info* info) {
    constexpr size_t kSize = offsetof(mra_continuous_info, motion_resolution) + sizeof(double);
    return Access::call(self, info && info->struct_size >= kSize, "get_info", [&](const T& d) {
      const ContinuousSpace& space = d.continuous_space();
      // The host reads `dimension` values of each array: they must all hold that many.
      if (space.lower.empty() || space.upper.size() != space.lower.size() ||
          space.wraps.size() != space.lower.size())
        throw Error("get_info: continuous_space() has " + std::to_string(space.lower.size()) +
                        " lower, " + std::to_string(space.upper.size()) + " upper and " +
                        std::to_string(space.wraps.size()) +
                        " wraps values; they must be equal and >= 1",
                    nullptr, MRA_ERROR_INTERNAL);
      info->dimension = static_cast<uint32_t>(space.lower.size());
      info->lower = space.lower.data();
      info->upper = space.upper.data();
      info->wraps = space.wraps.data();
      info->motion_resolution = space.motion_resolution;
    });
  }
  static mra_status state_to_point(const mra_domain* self, const int32_t* state, double* p) {
    return Access::call(self, state && p, "state_to_point",
                        [&](const T& d) { d.state_to_point(state, p); });
  }
  static mra_status point_valid(const mra_domain* self, const double* p, int32_t* valid) {
    return Access::call(self, p && valid, "point_valid",
                        [&](const T& d) { *valid = d.point_valid(p) ? 1 : 0; });
  }
  static mra_status motion_valid(const mra_domain* self, const double* a, const double* b,
                                 int32_t* valid) {
    return Access::call(self, a && b && valid, "motion_valid",
                        [&](const T& d) { *valid = d.motion_valid(a, b) ? 1 : 0; });
  }
  static mra_status motion_cost(const mra_domain* self, const double* a, const double* b,
                                double* cost) {
    return Access::call(self, a && b && cost, "motion_cost",
                        [&](const T& d) { *cost = d.motion_cost(a, b); });
  }
  static mra_status get_goal(const mra_domain* self, mra_continuous_goal* goal) {
    constexpr size_t kSize = offsetof(mra_continuous_goal, tolerance) + sizeof(double);
    return Access::call(self, goal && goal->struct_size >= kSize && goal->point, "get_goal",
                        [&](const T& d) {
                          const ContinuousGoal g = d.continuous_goal();
                          // goal->point holds the space's dimension values, no more.
                          const size_t dimension = d.continuous_space().lower.size();
                          if (g.point.size() != dimension)
                            throw Error("get_goal: continuous_goal() has a point of " +
                                            std::to_string(g.point.size()) + " values in a " +
                                            std::to_string(dimension) + "-dimensional space",
                                        nullptr, MRA_ERROR_INTERNAL);
                          goal->kind = g.kind;
                          std::memcpy(goal->point, g.point.data(), g.point.size() * sizeof(double));
                          goal->tolerance = g.tolerance;
                        });
  }
  static mra_status goal_distance(const mra_domain* self, const double* p, double* distance) {
    return Access::call(self, p && distance, "goal_distance",
                        [&](const T& d) { *distance = d.goal_distance(p); });
  }
  static mra_status sample_goal(const mra_domain* self, uint64_t draw, double* p) {
    bool found = true;
    const mra_status status = Access::call(self, p != nullptr, "sample_goal",
                                           [&](const T& d) { found = d.sample_goal(draw, p); });
    if (status != MRA_OK || found) return status;
    return Access::fail(self, "sample_goal: no goal point from this draw", MRA_ERROR_NOT_FOUND);
  }
};

}  // namespace ext
}  // namespace mra::sdk
