// The text of small map files in the Moving AI formats the grid domains read.
#pragma once

#include <array>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace mra::test {

// A well-formed octile .map (grid2d) from rows of equal length.
inline std::string octile_map(const std::vector<std::string>& rows, const std::string& eol = "\n") {
  std::string text = "type octile" + eol + "height " + std::to_string(rows.size()) + eol +
                     "width " + std::to_string(rows.empty() ? 0 : rows[0].size()) + eol + "map" +
                     eol;
  for (const std::string& row : rows) text += row + eol;
  return text;
}

using Voxel = std::array<int32_t, 3>;

// A well-formed .3dmap (grid3d) of the given size and blocked voxels.
inline std::string voxel_map(int sx, int sy, int sz, const std::vector<Voxel>& blocked = {}) {
  std::ostringstream text;
  text << "voxel " << sx << " " << sy << " " << sz << "\n";
  for (const Voxel& v : blocked) text << v[0] << " " << v[1] << " " << v[2] << "\n";
  return text.str();
}

}  // namespace mra::test
