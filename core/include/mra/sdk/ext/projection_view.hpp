// A planner's view of the domain's mra.projection/1 (abi/ext/projection.h), through the host's
// checked adapter: counts within capacity, costs finite and > 0, heuristics and distances finite
// and >= 0, every lifted state projecting back onto its low state (the host checked them); a
// failed call throws (DomainView::fail). Header-only.
#pragma once

#include <mra/abi/ext/projection.h>
#include <mra/sdk/domain_view.hpp>
#include <mra/sdk/ext/extension_view.hpp>

#include <cstdint>
#include <string>

namespace mra::sdk {

class ProjectionView {
 public:
  // Throws Error "<who> needs extension mra.projection/1, which domain '...' does not provide"
  // when the domain lacks it; `domain` must outlive the view.
  ProjectionView(const DomainView& domain, const std::string& who)
      : domain_(domain),
        ext_(*static_cast<const mra_projection_extension*>(require_extension(
            domain, MRA_EXTENSION_PROJECTION, who, sizeof(mra_projection_extension)))) {
    info_.struct_size = sizeof info_;
    domain_.check("projection get_info", ext_.get_info(domain_.raw(), &info_));
  }

  uint32_t low_words() const { return info_.low_words; }
  uint32_t max_low_successors() const { return info_.max_low_successors; }
  uint32_t max_lifted() const { return info_.max_lifted; }

  void project(const int32_t* state, int32_t* low) const {
    domain_.check("projection project", ext_.project(domain_.raw(), state, low));
  }
  // The full states over `low` into `states` (room for max_lifted() of them); their number.
  uint32_t lift(const int32_t* low, int32_t* states) const {
    uint32_t count = 0;
    domain_.check("projection lift",
                  ext_.lift(domain_.raw(), low, info_.max_lifted, states, &count));
    return count;
  }
  // The low moves from `low` into `states` and `costs` (room for max_low_successors()).
  uint32_t expand_low(const int32_t* low, int32_t* states, double* costs) const {
    uint32_t count = 0;
    domain_.check(
        "projection expand_low",
        ext_.expand_low(domain_.raw(), low, info_.max_low_successors, states, costs, &count));
    return count;
  }
  double low_heuristic(const int32_t* low) const {
    double h = 0;
    domain_.check("projection low_heuristic", ext_.low_heuristic(domain_.raw(), low, &h));
    return h;
  }
  double low_distance(const int32_t* a, const int32_t* b) const {
    double d = 0;
    domain_.check("projection low_distance", ext_.low_distance(domain_.raw(), a, b, &d));
    return d;
  }
  void goal_projection(int32_t* low) const {
    domain_.check("projection goal_projection", ext_.goal_projection(domain_.raw(), low));
  }

 private:
  const DomainView& domain_;
  const mra_projection_extension& ext_;
  mra_projection_info info_{};
};

}  // namespace mra::sdk
