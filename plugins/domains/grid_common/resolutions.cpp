#include "grid_common/resolutions.hpp"

#include <mra/abi/domain.h>

namespace mra::grid_common {

using mra::sdk::Error;

void parse_resolutions(const mra::sdk::Config& config, const char* example, int64_t max_side,
                       std::vector<int32_t>& sizes, std::vector<std::string>& names) {
  std::vector<long long> values = {1};
  if (config.has("resolutions")) values = config.get_int_list("resolutions");
  const std::string key = "key 'resolutions': ";
  if (values.empty()) throw Error(key + "expected a list such as '" + example + "', got nothing");
  if (values.size() > MRA_MAX_RESOLUTIONS)
    throw Error(key + "at most " + std::to_string(MRA_MAX_RESOLUTIONS) + " resolutions, got " +
                std::to_string(values.size()));
  for (size_t i = 0; i < values.size(); ++i) {
    const long long v = values[i];
    // Odd sizes give every cell a centre cell (finest cell or voxel); nesting makes coarse states
    // coincide with fine ones, which is what lets the searches share states.
    if (v < 1 || v % 2 == 0)
      throw Error(key + std::to_string(v) + " is not a positive odd integer");
    if (v > max_side)
      throw Error(key + std::to_string(v) + " exceeds the largest grid side " +
                  std::to_string(max_side));
    if (i == 0 && v != 1)
      throw Error(key + "the first resolution must be 1, got " + std::to_string(v));
    if (i > 0 && v <= values[i - 1])
      throw Error(key + "must be strictly ascending, but " + std::to_string(v) + " follows " +
                  std::to_string(values[i - 1]));
    if (i > 0 && v % values[i - 1] != 0)
      throw Error(key + std::to_string(values[i - 1]) + " does not divide " + std::to_string(v) +
                  " (each resolution must divide the next)");
    sizes.push_back(static_cast<int32_t>(v));
    names.push_back(std::to_string(v));
  }
}

}  // namespace mra::grid_common
