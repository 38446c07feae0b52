// A planner's view of the domain's mra.continuous_space/1 (abi/ext/continuous_space.h), through
// the host's checked adapter: every value it returns has been checked by the host (finite, in
// the bounds, a known goal kind), and a failed call throws (DomainView::fail: Error with the
// host's message naming the domain, or OutOfMemory). Header-only.
#pragma once

#include <mra/abi/ext/continuous_space.h>
#include <mra/sdk/domain_view.hpp>
#include <mra/sdk/ext/extension_view.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace mra::sdk {

class ContinuousSpaceView {
 public:
  // Throws Error "<who> needs extension mra.continuous_space/1, which domain '...' does not
  // provide" when the domain lacks it; `domain` must outlive the view.
  ContinuousSpaceView(const DomainView& domain, const std::string& who)
      : domain_(domain),
        ext_(*static_cast<const mra_continuous_space_extension*>(require_extension(
            domain, MRA_EXTENSION_CONTINUOUS_SPACE, who, sizeof(mra_continuous_space_extension)))) {
    mra_continuous_info info{};
    info.struct_size = sizeof info;
    check("continuous_space get_info", ext_.get_info(raw(), &info));
    lower_.assign(info.lower, info.lower + info.dimension);
    upper_.assign(info.upper, info.upper + info.dimension);
    wraps_.assign(info.wraps, info.wraps + info.dimension);
    motion_resolution_ = info.motion_resolution;
  }

  uint32_t dimension() const { return uint32_t(lower_.size()); }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  bool wraps(uint32_t i) const { return wraps_[i] != 0; }
  double motion_resolution() const { return motion_resolution_; }

  void point_of(const int32_t* state, double* point) const {
    check("continuous_space state_to_point", ext_.state_to_point(raw(), state, point));
  }
  std::vector<double> point_of(const int32_t* state) const {
    std::vector<double> point(dimension());
    point_of(state, point.data());
    return point;
  }
  bool valid(const double* point) const {
    int32_t valid = 0;
    check("continuous_space point_valid", ext_.point_valid(raw(), point, &valid));
    return valid != 0;
  }
  bool motion_valid(const double* from, const double* to) const {
    int32_t valid = 0;
    check("continuous_space motion_valid", ext_.motion_valid(raw(), from, to, &valid));
    return valid != 0;
  }
  double motion_cost(const double* from, const double* to) const {
    double cost = 0;
    check("continuous_space motion_cost", ext_.motion_cost(raw(), from, to, &cost));
    return cost;
  }
  struct Goal {
    uint32_t kind = MRA_CONTINUOUS_GOAL_STATE;
    std::vector<double> point;
    double tolerance = 0.0;
  };
  // The current problem's goal.
  Goal goal() const {
    Goal goal;
    goal.point.assign(dimension(), 0.0);
    mra_continuous_goal raw_goal{sizeof(mra_continuous_goal), 0, goal.point.data(), 0.0};
    check("continuous_space get_goal", ext_.get_goal(raw(), &raw_goal));
    goal.kind = raw_goal.kind;
    goal.tolerance = raw_goal.tolerance;
    return goal;
  }
  double goal_distance(const double* point) const {
    double distance = 0;
    check("continuous_space goal_distance", ext_.goal_distance(raw(), point, &distance));
    return distance;
  }
  // False when this draw gave no goal point.
  bool sample_goal(uint64_t draw, double* point) const {
    const mra_status status = ext_.sample_goal(raw(), draw, point);
    if (status == MRA_ERROR_NOT_FOUND) return false;
    check("continuous_space sample_goal", status);
    return true;
  }
  // Whether `point` satisfies `goal`: within the tolerance of a region, or within a relative
  // 1e-9 of a goal point (the host's path check uses the same rule).
  bool satisfies(const Goal& goal, const double* point) const {
    if (goal.kind == MRA_CONTINUOUS_GOAL_REGION) return goal_distance(point) <= goal.tolerance;
    for (uint32_t i = 0; i < dimension(); ++i)
      if (std::fabs(point[i] - goal.point[i]) > 1e-9 * std::max(1.0, std::fabs(goal.point[i])))
        return false;
    return true;
  }
  // The cost of the path through `count` points: the sum of its motions' costs.
  double path_cost(const double* points, uint32_t count) const {
    double cost = 0;
    for (uint32_t i = 0; i + 1 < count; ++i)
      cost += motion_cost(points + size_t(i) * dimension(), points + size_t(i + 1) * dimension());
    return cost;
  }

 private:
  const mra_domain* raw() const { return domain_.raw(); }
  void check(const char* call, mra_status status) const { domain_.check(call, status); }
  const DomainView& domain_;
  const mra_continuous_space_extension& ext_;
  std::vector<double> lower_, upper_;
  std::vector<uint8_t> wraps_;
  double motion_resolution_ = 0.0;
};

}  // namespace mra::sdk
