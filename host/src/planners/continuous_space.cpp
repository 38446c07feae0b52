#include "planners/continuous_space.hpp"

#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <sstream>

namespace mra::host {

std::string missing_extension(const std::string& label, const std::string& algorithm,
                              const char* extension, const loader::AbiDomain& domain) {
  return "planner '" + label + "': algorithm '" + algorithm + "' needs extension " + extension +
         ", which domain '" + printable(domain.plugin().id(), 200) + "' does not provide";
}

void fill_continuous_result(PlannerResult& out, const ContinuousSpace& space) {
  const uint32_t n = space.dimension();
  out.path_length = uint32_t(out.points.size() / n);
  out.cost = 0;
  for (size_t i = 0; i + 1 < out.path_length; ++i)
    out.cost += space.motion_cost(out.points.data() + i * n, out.points.data() + (i + 1) * n);
  out.status = TrialStatus::kSolved;
}

// ---- The continuous path check --------------------------------------------------------------

std::string check_continuous_path(const ContinuousSpace& space, const std::vector<double>& points,
                                  const int32_t* start, double cost) {
  const uint32_t n = space.dimension();
  if (points.empty() || points.size() % n != 0) return "the path is empty or malformed";
  const size_t count = points.size() / n;
  auto point = [&](size_t i) { return points.data() + i * n; };
  for (double v : points)
    if (!std::isfinite(v)) return "the path holds a coordinate that is not finite";
  const std::vector<double> start_point = space.point_of(start);
  for (uint32_t i = 0; i < n; ++i)
    if (point(0)[i] != start_point[i])
      return "the path does not begin at the start " + space.point_text(start_point.data());
  for (size_t i = 0; i < count; ++i) {
    for (uint32_t d = 0; d < n; ++d)
      if (point(i)[d] < space.lower()[d] || point(i)[d] > space.upper()[d])
        return "point " + std::to_string(i) + " " + space.point_text(point(i)) +
               " is outside the bounds";
    if (!space.valid(point(i)))
      return "point " + std::to_string(i) + " " + space.point_text(point(i)) + " is not valid";
  }
  if (!space.satisfies(space.goal(), point(count - 1)))
    return "the path does not end in the goal (it ends at " + space.point_text(point(count - 1)) +
           ")";
  double summed = 0;
  for (size_t i = 0; i + 1 < count; ++i) {
    if (!space.motion_valid(point(i), point(i + 1)))
      return "motion " + std::to_string(i) + " is not valid (" + space.point_text(point(i)) +
             " -> " + space.point_text(point(i + 1)) + ")";
    summed += space.motion_cost(point(i), point(i + 1));
  }
  if (std::fabs(summed - cost) > 1e-9 * std::max(1.0, std::fabs(cost))) {
    std::ostringstream s;
    s << std::setprecision(12) << "the motions sum to " << summed << " but the planner reported "
      << cost;
    return s.str();
  }
  return "";
}

}  // namespace mra::host
