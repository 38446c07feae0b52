#include "picture/title.hpp"

#include <mra/sdk/ext/render_png.hpp>

namespace mra::picture {

std::string title(const mra_render_request& request) {
  const std::string path = request.path ? request.path : "";
  std::string stem = path.substr(path.find_last_of('/') + 1);
  stem = stem.substr(0, stem.rfind('.'));
  const char* label = mra::sdk::render_label(request);
  std::string planner = label ? label : stem, problem;
  const size_t at = stem.rfind("-problem");
  if (at != std::string::npos && at > 0 && at + 8 < stem.size()) {
    problem = stem.substr(at + 8);
    if (!label) planner = stem.substr(0, at);
  }
  std::string text = planner;
  if (!problem.empty()) text += ", problem " + problem;
  text += ": " + std::to_string(request.expanded_count) + " expansions";
  const mra::sdk::RenderPoints points = mra::sdk::render_points(request);
  if (request.path_count > 0)
    text += ", path of " + std::to_string(request.path_count) + " states";
  else if (points.count > 0)
    text += ", path of " + std::to_string(points.count) + " points";
  return text;
}

}  // namespace mra::picture
