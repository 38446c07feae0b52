#include "grid3d.hpp"

#include <png.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace mra::grid3d {

using mra::sdk::Config;
using mra::sdk::Error;
using mra::sdk::Problem;

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt3 = 1.73205080756887729353;
// Bounds rejection sampling: a map whose chosen space is nearly empty fails in well under a
// second instead of spinning.
constexpr uint64_t kMaxDrawsPerProblem = 1000000;
constexpr long long kMaxRandomProblems = 10000000;
// The RGB buffer of a picture is 3 * side^2 bytes; 16384 is already 768 MB.
constexpr long long kMaxPngSide = 16384;

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

std::string point_text(long long x, long long y, long long z) {
  return "(" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + ")";
}

std::string dims_text(uint64_t x, uint64_t y, uint64_t z) {
  return std::to_string(x) + "x" + std::to_string(y) + "x" + std::to_string(z);
}

void strip_line_end(std::string& line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// Fields separated by runs of spaces or tabs.
void split_fields(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i == line.size()) break;
    const size_t begin = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    fields.push_back(line.substr(begin, i - begin));
  }
}

// The whole text as one decimal integer without overflow; callers check the range.
bool parse_integer(const std::string& text, long long& value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtoll(text.c_str(), &end, 10);
  return errno == 0 && *end == '\0' && !std::isspace(static_cast<unsigned char>(text[0]));
}

bool parse_real(const std::string& text, double& value) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return errno == 0 && *end == '\0' && std::isfinite(value);
}

// Exactly uniform on [0, n) and identical on every platform, unlike
// std::uniform_int_distribution, whose algorithm the standard leaves open.
uint64_t uniform_below(std::mt19937_64& rng, uint64_t n) {
  const uint64_t max = std::numeric_limits<uint64_t>::max();
  const uint64_t limit = max - max % n;  // a multiple of n
  uint64_t r;
  do r = rng();
  while (r >= limit);
  return r % n;
}

std::ifstream open_input(const std::string& path, const char* what) {
  std::error_code ignored;
  std::ifstream in(path, std::ios::binary);
  // A directory opens fine as a stream and then reads as an empty file; say what it is.
  if (!in || std::filesystem::is_directory(path, ignored))
    throw Error(std::string("cannot open ") + what + " file " + in_quotes(path));
  return in;
}

}  // namespace

Bitset::Bitset(size_t bit_count, bool value)
    : words_((bit_count + 63) / 64, value ? ~uint64_t{0} : 0), bit_count_(bit_count) {
  if (value && (bit_count & 63) != 0) words_.back() = (uint64_t{1} << (bit_count & 63)) - 1;
}

size_t Bitset::count() const {
  size_t n = 0;
  for (uint64_t w : words_) n += static_cast<size_t>(__builtin_popcountll(w));
  return n;
}

// ---- Construction ------------------------------------------------------------------------------

Grid3D::Grid3D(const Config& config) {
  config.reject_unknown_keys({"map", "resolutions", "scale", "heuristic", "png_max_size"});
  parse_resolutions(config);
  const std::string heuristic = config.get_string("heuristic", "euclidean");
  if (heuristic == "euclidean")
    heuristic_ = Heuristic::kEuclidean;
  else if (heuristic == "octile")
    heuristic_ = Heuristic::kOctile;
  else
    throw Error("key 'heuristic': expected 'euclidean' or 'octile', got " + in_quotes(heuristic));
  png_max_size_ = config.get_int("png_max_size", 1024);
  if (png_max_size_ < 1 || png_max_size_ > kMaxPngSide)
    throw Error("key 'png_max_size': expected an integer in [1, " + std::to_string(kMaxPngSide) +
                "], got " + std::to_string(png_max_size_));
  map_path_ = config.require_path("map");
  read_map(map_path_);
  parse_scale(config);
  build_levels();
}

void Grid3D::parse_resolutions(const Config& config) {
  std::vector<long long> values = {1};
  if (config.has("resolutions")) values = config.get_int_list("resolutions");
  const std::string key = "key 'resolutions': ";
  if (values.empty()) throw Error(key + "expected a list such as '1,9,27', got nothing");
  if (values.size() > MRA_MAX_RESOLUTIONS)
    throw Error(key + "at most " + std::to_string(MRA_MAX_RESOLUTIONS) + " resolutions, got " +
                std::to_string(values.size()));
  for (size_t i = 0; i < values.size(); ++i) {
    const long long v = values[i];
    // Odd sizes give every cell a centre voxel; nesting makes coarse states coincide with fine
    // ones, which is what lets the searches share states.
    if (v < 1 || v % 2 == 0)
      throw Error(key + std::to_string(v) + " is not a positive odd integer");
    if (v > kMaxSide)
      throw Error(key + std::to_string(v) + " exceeds the largest grid side " +
                  std::to_string(kMaxSide));
    if (i == 0 && v != 1)
      throw Error(key + "the first resolution must be 1, got " + std::to_string(v));
    if (i > 0 && v <= values[i - 1])
      throw Error(key + "must be strictly ascending, but " + std::to_string(v) + " follows " +
                  std::to_string(values[i - 1]));
    if (i > 0 && v % values[i - 1] != 0)
      throw Error(key + std::to_string(values[i - 1]) + " does not divide " + std::to_string(v) +
                  " (each resolution must divide the next)");
    resolutions_.push_back(static_cast<int32_t>(v));
    resolution_names_.push_back(std::to_string(v));
  }
}

void Grid3D::read_map(const std::string& path) {
  std::ifstream in = open_input(path, "map");
  const std::string where = "map file " + in_quotes(path) + ", line ";
  std::string line;
  std::vector<std::string> fields;
  const char* const kHeader = "voxel <X> <Y> <Z>";

  if (!std::getline(in, line))
    throw Error(where + "1: expected '" + kHeader + "', got end of file");
  strip_line_end(line);
  split_fields(line, fields);
  if (fields.size() != 4 || fields[0] != "voxel")
    throw Error(where + "1: expected '" + kHeader + "', got " + in_quotes(trim(line)));
  uint32_t dims[3];
  static const char* const kAxes[3] = {"X", "Y", "Z"};
  for (int a = 0; a < 3; ++a) {
    long long v = 0;
    if (!parse_integer(fields[1 + a], v) || v < 1)
      throw Error(where + "1: " + kAxes[a] + " must be a positive integer, got " +
                  in_quotes(fields[1 + a]));
    if (v > kMaxSide)
      throw Error(where + "1: " + kAxes[a] + " " + fields[1 + a] +
                  " exceeds the largest grid side " + std::to_string(kMaxSide));
    dims[a] = static_cast<uint32_t>(v);
  }
  map_x_ = dims[0];
  map_y_ = dims[1];
  map_z_ = dims[2];
  const uint64_t voxels = uint64_t{map_x_} * map_y_ * map_z_;
  if (voxels > kMaxMapVoxels)
    throw Error(where + "1: a " + dims_text(map_x_, map_y_, map_z_) + " map has more than " +
                std::to_string(kMaxMapVoxels) + " voxels");

  map_free_ = Bitset(static_cast<size_t>(voxels), true);
  size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    strip_line_end(line);
    split_fields(line, fields);
    if (fields.empty()) continue;
    const std::string at = where + std::to_string(line_number) + ": ";
    long long c[3] = {};
    if (fields.size() != 3 || !parse_integer(fields[0], c[0]) || !parse_integer(fields[1], c[1]) ||
        !parse_integer(fields[2], c[2]))
      throw Error(at + "expected a blocked voxel 'x y z' of three integers, got " +
                  in_quotes(trim(line)));
    if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= map_x_ || c[1] >= map_y_ || c[2] >= map_z_)
      throw Error(at + "voxel " + point_text(c[0], c[1], c[2]) + " is outside the " +
                  dims_text(map_x_, map_y_, map_z_) + " map");
    map_free_.reset((static_cast<size_t>(c[2]) * map_y_ + static_cast<size_t>(c[1])) * map_x_ +
                    static_cast<size_t>(c[0]));
  }
  if (in.bad()) throw Error("cannot read map file " + in_quotes(path));
}

void Grid3D::parse_scale(const Config& config) {
  const long long scale = config.get_int("scale", 1);
  if (scale < 1) throw Error("key 'scale': expected an integer >= 1, got " + std::to_string(scale));
  const uint32_t longest = std::max({map_x_, map_y_, map_z_});
  if (scale > kMaxSide || scale * longest > kMaxSide)
    throw Error("key 'scale': " + std::to_string(scale) + " makes a side longer than " +
                std::to_string(kMaxSide));
  scale_ = static_cast<uint32_t>(scale);
  size_x_ = scale_ * map_x_;
  size_y_ = scale_ * map_y_;
  size_z_ = scale_ * map_z_;
}

void Grid3D::build_levels() {
  // Refused before anything is allocated: a small k on a big upscale has more cells than memory.
  for (size_t j = 1; j < resolutions_.size(); ++j) {
    const uint64_t k = static_cast<uint64_t>(resolutions_[j]);
    const uint64_t cx = size_x_ / k, cy = size_y_ / k, cz = size_z_ / k;
    // Each factor is below 2^30, so only the second product can overflow; test it by division.
    if (cz != 0 && cx * cy > kMaxLevelCells / cz)
      throw Error("keys 'resolutions' and 'scale': resolution " + std::to_string(k) + " at scale " +
                  std::to_string(scale_) + " has " + dims_text(cx, cy, cz) +
                  " cells, more than the " + std::to_string(kMaxLevelCells) +
                  " a level may hold; drop the small resolution or lower the scale");
  }
  x_of_.resize(size_x_);
  for (uint32_t x = 0; x < size_x_; ++x) x_of_[x] = x / scale_;
  y_base_.resize(size_y_);
  for (uint32_t y = 0; y < size_y_; ++y) y_base_[y] = size_t{y / scale_} * map_x_;
  z_base_.resize(size_z_);
  for (uint32_t z = 0; z < size_z_; ++z) z_base_[z] = size_t{z / scale_} * map_x_ * map_y_;

  levels_.resize(resolutions_.size());
  for (size_t j = 0; j < resolutions_.size(); ++j) {
    Level& level = levels_[j];
    const uint32_t k = static_cast<uint32_t>(resolutions_[j]);
    level.size = k;
    level.half = k / 2;
    level.cells_x = size_x_ / k;
    level.cells_y = size_y_ / k;
    level.cells_z = size_z_ / k;
    level.plane = size_t{level.cells_x} * level.cells_y;
    static const double kUnitCost[4] = {0.0, 1.0, kSqrt2, kSqrt3};
    for (uint32_t n = 0; n < 26; ++n) {
      level.cost[n] = k * kUnitCost[kMoves.axes[n]];
      for (int a = 0; a < 3; ++a) level.step[n][a] = static_cast<int32_t>(k) * kMoves.d[n][a];
    }
    if (j == 0) continue;  // the finest level tests the original map itself

    const uint64_t cells = uint64_t{level.plane} * level.cells_z;
    // Start all free and clear every cell that holds a blocked voxel. The maps are mostly free
    // (DA1: 140k blocked of 62M voxels), so visiting the blocked voxels is far cheaper than
    // testing each cell's k^3 voxels, and needs no voxel-sized prefix-sum table (250 MB on DA1).
    level.free_cells = Bitset(static_cast<size_t>(cells), true);
    if (cells == 0) continue;
    const uint64_t s = scale_;
    auto cell_range = [&](uint64_t original, uint32_t cell_count, uint64_t& lo, uint64_t& hi) {
      lo = original * s / k;
      hi = std::min<uint64_t>((original * s + s - 1) / k, cell_count - 1);
      return lo <= hi;
    };
    map_free_.for_each_clear([&](size_t voxel) {
      const uint64_t ox = voxel % map_x_, rest = voxel / map_x_;
      const uint64_t oy = rest % map_y_, oz = rest / map_y_;
      uint64_t x0, x1, y0, y1, z0, z1;
      if (!cell_range(ox, level.cells_x, x0, x1) || !cell_range(oy, level.cells_y, y0, y1) ||
          !cell_range(oz, level.cells_z, z0, z1))
        return;
      for (uint64_t cz = z0; cz <= z1; ++cz)
        for (uint64_t cy = y0; cy <= y1; ++cy)
          for (uint64_t cx = x0; cx <= x1; ++cx)
            level.free_cells.reset(static_cast<size_t>(cz * level.plane + cy * level.cells_x + cx));
    });
  }
}

// ---- Problems ----------------------------------------------------------------------------------

void Grid3D::set_problem(const int32_t* start, const int32_t* goal) {
  auto check = [&](const char* name, const int32_t* s) {
    const uint32_t ux = static_cast<uint32_t>(s[0]), uy = static_cast<uint32_t>(s[1]),
                   uz = static_cast<uint32_t>(s[2]);
    if (ux >= size_x_ || uy >= size_y_ || uz >= size_z_)
      throw Error(std::string(name) + " " + point_text(s[0], s[1], s[2]) + " is outside the " +
                  dims_text(size_x_, size_y_, size_z_) + " grid");
    if (!is_free(s[0], s[1], s[2]))
      throw Error(std::string(name) + " " + point_text(s[0], s[1], s[2]) + " is blocked");
  };
  check("start", start);
  check("goal", goal);
  std::copy(start, start + 3, start_);
  std::copy(goal, goal + 3, goal_);
  has_problem_ = true;
}

std::vector<Problem> Grid3D::load_problems(const Config& problems) {
  const std::string& kind = problems.require("kind");
  if (kind == "random") return load_random(problems);
  if (kind == "scenario") return load_scenario(problems);
  throw Error("key 'kind': expected 'random' or 'scenario', got " + in_quotes(kind));
}

void Grid3D::ensure_components() {
  if (!run_label_.empty() || map_free_.count() == 0) return;
  const size_t rows = size_t{map_y_} * map_z_;
  run_begin_.assign(rows + 1, 0);
  run_x_.clear();
  for (size_t row = 0; row < rows; ++row) {
    if (run_x_.size() >= std::numeric_limits<uint32_t>::max() - size_t{map_x_})
      throw Error("map file " + in_quotes(map_path_) + ": too many runs of free voxels to label");
    run_begin_[row] = static_cast<uint32_t>(run_x_.size());
    const size_t base = row * map_x_;
    uint32_t x = 0;
    while (x < map_x_) {
      while (x < map_x_ && !map_free_.test(base + x)) ++x;
      if (x == map_x_) break;
      const uint32_t begin = x;
      while (x < map_x_ && map_free_.test(base + x)) ++x;
      run_x_.push_back(RunSpan{begin, x});
    }
  }
  run_begin_[rows] = static_cast<uint32_t>(run_x_.size());

  // Union-find over runs: runs of face-adjacent rows whose x ranges overlap are connected.
  std::vector<uint32_t> parent(run_x_.size());
  for (uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
  auto find = [&](uint32_t i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  auto join_rows = [&](size_t a, size_t b) {
    uint32_t i = run_begin_[a], j = run_begin_[b];
    const uint32_t i_end = run_begin_[a + 1], j_end = run_begin_[b + 1];
    while (i < i_end && j < j_end) {
      const RunSpan& p = run_x_[i];
      const RunSpan& q = run_x_[j];
      if (p.begin < q.end && q.begin < p.end) {
        const uint32_t ri = find(i), rj = find(j);
        if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
      }
      if (p.end < q.end)
        ++i;
      else
        ++j;
    }
  };
  for (uint32_t oz = 0; oz < map_z_; ++oz)
    for (uint32_t oy = 0; oy < map_y_; ++oy) {
      const size_t row = size_t{oz} * map_y_ + oy;
      if (oy + 1 < map_y_) join_rows(row, row + 1);
      if (oz + 1 < map_z_) join_rows(row, row + map_y_);
    }
  run_label_.resize(run_x_.size());
  for (uint32_t i = 0; i < run_label_.size(); ++i) run_label_[i] = find(i) + 1;
}

uint32_t Grid3D::component_of(int32_t x, int32_t y, int32_t z) const {
  const uint32_t ox = static_cast<uint32_t>(x) / scale_;
  const size_t row =
      size_t{static_cast<uint32_t>(z) / scale_} * map_y_ + static_cast<uint32_t>(y) / scale_;
  const auto first = run_x_.begin() + run_begin_[row], last = run_x_.begin() + run_begin_[row + 1];
  const auto it =
      std::upper_bound(first, last, ox, [](uint32_t v, const RunSpan& r) { return v < r.end; });
  if (it == last || it->begin > ox) return 0;
  return run_label_[static_cast<size_t>(it - run_x_.begin())];
}

std::vector<Problem> Grid3D::load_random(const Config& problems) {
  problems.reject_unknown_keys({"kind", "count", "seed", "lattice", "connected", "min_distance"});
  const long long count = Config::parse_int("count", problems.require("count"));
  if (count < 1 || count > kMaxRandomProblems)
    throw Error("key 'count': expected an integer in [1, " + std::to_string(kMaxRandomProblems) +
                "], got " + std::to_string(count));
  const long long seed = problems.get_int("seed", 1);
  const std::string lattice = problems.get_string("lattice", "finest");
  if (lattice != "finest" && lattice != "coarsest")
    throw Error("key 'lattice': expected 'finest' or 'coarsest', got " + in_quotes(lattice));
  const bool connected = problems.get_bool("connected", true);
  const double min_distance = problems.get_double("min_distance", 0.0);
  if (!(min_distance >= 0.0) || !std::isfinite(min_distance))
    throw Error("key 'min_distance': expected a number >= 0, got " +
                problems.get_string("min_distance", ""));

  const size_t level_index = lattice == "finest" ? 0 : levels_.size() - 1;
  const Level& level = levels_[level_index];
  const std::string space_name =
      "the " + lattice + " space (resolution " + resolution_names_[level_index] + ")";

  // Only whether there are fewer than two matters; an upscaled free voxel alone is s^3 states.
  uint64_t state_count = 0;
  if (level_index == 0) {
    state_count = map_free_.count();
    if (scale_ > 1 && state_count > 0) state_count = std::numeric_limits<uint64_t>::max();
  } else {
    state_count = level.free_cells.count();
  }
  if (state_count < 2)
    throw Error("kind random: " + space_name + " has " + std::to_string(state_count) +
                " free states, too few for a start and a different goal");
  if (connected) ensure_components();

  std::mt19937_64 rng(static_cast<uint64_t>(seed));
  auto draw = [&](int32_t* s) {
    if (level_index == 0) {
      s[0] = static_cast<int32_t>(uniform_below(rng, size_x_));
      s[1] = static_cast<int32_t>(uniform_below(rng, size_y_));
      s[2] = static_cast<int32_t>(uniform_below(rng, size_z_));
      return is_free(s[0], s[1], s[2]);
    }
    const uint64_t cx = uniform_below(rng, level.cells_x);
    const uint64_t cy = uniform_below(rng, level.cells_y);
    const uint64_t cz = uniform_below(rng, level.cells_z);
    s[0] = static_cast<int32_t>(cx * level.size + level.half);
    s[1] = static_cast<int32_t>(cy * level.size + level.half);
    s[2] = static_cast<int32_t>(cz * level.size + level.half);
    return level.free_cells.test(cz * level.plane + cy * level.cells_x + cx);
  };

  std::vector<Problem> out;
  out.reserve(static_cast<size_t>(count));
  for (long long i = 0; i < count; ++i) {
    uint64_t draws = 0;
    auto give_up = [&] {
      std::ostringstream message;
      message << "kind random: gave up on problem " << i + 1 << " of " << count << " after "
              << kMaxDrawsPerProblem << " draws: too few pairs of distinct states in " << space_name
              << (connected ? " that are connected" : "");
      if (min_distance > 0) message << " and at least " << min_distance << " apart";
      throw Error(message.str());
    };
    int32_t s[3], g[3];
    for (;;) {
      do {
        if (++draws > kMaxDrawsPerProblem) give_up();
      } while (!draw(s));
      do {
        if (++draws > kMaxDrawsPerProblem) give_up();
      } while (!draw(g));
      if (std::equal(s, s + 3, g)) continue;
      if (connected && component_of(s[0], s[1], s[2]) != component_of(g[0], g[1], g[2])) continue;
      if (octile_distance(s, g) < min_distance) continue;
      break;
    }
    out.push_back(Problem{{s[0], s[1], s[2]}, {g[0], g[1], g[2]}, -1.0});
  }
  return out;
}

std::vector<Problem> Grid3D::load_scenario(const Config& problems) {
  problems.reject_unknown_keys({"kind", "file", "first", "count"});
  const std::string path = problems.require_path("file");
  const long long first = problems.get_int("first", 0);
  if (first < 0) throw Error("key 'first': expected an integer >= 0, got " + std::to_string(first));
  const bool has_count = problems.has("count");
  const long long count_key = problems.get_int("count", 0);
  if (has_count && count_key < 1)
    throw Error("key 'count': expected an integer >= 1, got " + std::to_string(count_key));

  std::ifstream in = open_input(path, "scenario");
  const std::string where = "scenario file " + in_quotes(path) + ", line ";
  std::string line;
  size_t line_number = 1;
  if (!std::getline(in, line)) throw Error(where + "1: expected 'version 1', got end of file");
  strip_line_end(line);
  const std::string version = trim(line);
  if (version != "version 1" && version != "version 1.0")
    throw Error(where + "1: expected 'version 1', got " + in_quotes(version));
  ++line_number;
  // The map's name, as the benchmark wrote it; the map itself comes from the domain config.
  if (!std::getline(in, line)) throw Error(where + "2: expected the map name, got end of file");
  strip_line_end(line);
  if (trim(line).empty()) throw Error(where + "2: expected the map name, got an empty line");

  static const char* const kFieldNames[8] = {"sx", "sy", "sz",           "gx",
                                             "gy", "gz", "optimal_cost", "ratio"};
  std::vector<std::string> fields;
  std::vector<Problem> rows;
  while (std::getline(in, line)) {
    ++line_number;
    strip_line_end(line);
    split_fields(line, fields);
    if (fields.empty()) continue;
    const std::string at = where + std::to_string(line_number) + ": ";
    if (fields.size() != 8)
      throw Error(at + "expected 8 fields 'sx sy sz gx gy gz optimal_cost ratio', got " +
                  std::to_string(fields.size()));
    long long ints[6] = {};
    for (int f = 0; f < 6; ++f)
      if (!parse_integer(fields[f], ints[f]))
        throw Error(at + "field '" + kFieldNames[f] +
                    "' is not an integer: " + in_quotes(fields[f]));
    double reals[2] = {};
    for (int f = 6; f < 8; ++f)
      if (!parse_real(fields[f], reals[f - 6]) || reals[f - 6] < 0)
        throw Error(at + "field '" + kFieldNames[f] +
                    "' is not a number >= 0: " + in_quotes(fields[f]));
    Problem problem;
    for (int end = 0; end < 2; ++end) {
      const long long x = ints[3 * end], y = ints[3 * end + 1], z = ints[3 * end + 2];
      const char* name = end == 0 ? "start" : "goal";
      if (x < 0 || y < 0 || z < 0 || x >= map_x_ || y >= map_y_ || z >= map_z_)
        throw Error(at + name + " " + point_text(x, y, z) + " is outside the " +
                    dims_text(map_x_, map_y_, map_z_) + " map");
      if (!map_free_.test((static_cast<size_t>(z) * map_y_ + static_cast<size_t>(y)) * map_x_ +
                          static_cast<size_t>(x)))
        throw Error(at + name + " " + point_text(x, y, z) + " is blocked in map " +
                    in_quotes(map_path_));
      // Upscaled, the original voxel becomes an s^3 block; its centre is the natural
      // representative (the lower middle for an even scale).
      const int64_t s = scale_, offset = (s - 1) / 2;
      (end == 0 ? problem.start : problem.goal) = {static_cast<int32_t>(x * s + offset),
                                                   static_cast<int32_t>(y * s + offset),
                                                   static_cast<int32_t>(z * s + offset)};
    }
    // Upscaled, the row's optimum is no longer the optimum of the finer grid.
    problem.reference_cost = upscaled() ? -1.0 : reals[0];
    rows.push_back(std::move(problem));
  }
  if (in.bad()) throw Error("cannot read scenario file " + in_quotes(path));

  const long long total = static_cast<long long>(rows.size());
  if (total == 0) throw Error("scenario file " + in_quotes(path) + " has no problems");
  if (first >= total)
    throw Error("key 'first': " + std::to_string(first) + " is out of range, scenario file " +
                in_quotes(path) + " has " + std::to_string(total) + " problems");
  const long long count = has_count ? count_key : total - first;
  if (count > total - first)
    throw Error("key 'count': first " + std::to_string(first) + " + count " +
                std::to_string(count) + " exceeds the " + std::to_string(total) +
                " problems of scenario file " + in_quotes(path));
  return std::vector<Problem>(rows.begin() + first, rows.begin() + first + count);
}

std::string Grid3D::state_to_text(const int32_t* state) const {
  return point_text(state[0], state[1], state[2]);
}

// ---- Pictures ----------------------------------------------------------------------------------

namespace {

struct Rgb {
  uint8_t r, g, b;
};

class Canvas {
 public:
  Canvas(int64_t width, int64_t height)
      : width_(width), height_(height), pixels_(static_cast<size_t>(width * height * 3), 0) {}

  void set(int64_t x, int64_t y, Rgb c) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    uint8_t* p = &pixels_[static_cast<size_t>((y * width_ + x) * 3)];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  void square(int64_t cx, int64_t cy, int64_t half, Rgb c) {
    for (int64_t y = cy - half; y <= cy + half; ++y)
      for (int64_t x = cx - half; x <= cx + half; ++x) set(x, y, c);
  }
  void disc(int64_t cx, int64_t cy, int64_t radius, Rgb c) {
    for (int64_t y = -radius; y <= radius; ++y)
      for (int64_t x = -radius; x <= radius; ++x)
        if (x * x + y * y <= radius * radius) set(cx + x, cy + y, c);
  }
  // Bresenham, stamping a disc per step for thickness.
  void line(int64_t x0, int64_t y0, int64_t x1, int64_t y1, int64_t radius, Rgb c) {
    const int64_t dx = std::llabs(x1 - x0), dy = -std::llabs(y1 - y0);
    const int64_t sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    int64_t err = dx + dy;
    for (;;) {
      disc(x0, y0, radius, c);
      if (x0 == x1 && y0 == y1) break;
      const int64_t e2 = 2 * err;
      if (e2 >= dy) {
        err += dy;
        x0 += sx;
      }
      if (e2 <= dx) {
        err += dx;
        y0 += sy;
      }
    }
  }
  const uint8_t* data() const { return pixels_.data(); }

 private:
  int64_t width_, height_;
  std::vector<uint8_t> pixels_;
};

// The palette of grid2d, so pictures of both domains read alike: light, mutually distinct tints
// for the queues' expansions behind the saturated blue path and the green and red endpoints.
constexpr Rgb kQueueColors[8] = {{250, 200, 90},  {120, 200, 250}, {170, 230, 130},
                                 {235, 150, 235}, {250, 140, 120}, {160, 160, 250},
                                 {120, 225, 210}, {205, 175, 125}};
constexpr Rgb kEmptyColumn = {255, 255, 255};
// A column's shade runs from kLowest (its top blocked voxel at z = 0) to kHighest (at the top
// of the map): darker is taller, and even the lowest obstacle stays distinct from white.
constexpr int kLowest = 225, kHighest = 35;
constexpr Rgb kPath = {20, 60, 230};
constexpr Rgb kStart = {0, 170, 0};
constexpr Rgb kGoal = {220, 0, 0};

}  // namespace

void Grid3D::render_png(const mra_render_request& request) const {
  if (request.struct_size < sizeof(mra_render_request))
    throw Error("render_png: request struct_size " + std::to_string(request.struct_size) +
                " is smaller than " + std::to_string(sizeof(mra_render_request)));
  if (!request.path || !*request.path) throw Error("render_png: no output path");
  const std::string path = request.path;
  if (request.expanded_count > 0 && (!request.expanded_states || !request.expanded_queue))
    throw Error("render_png " + in_quotes(path) + ": expanded states or queues are NULL");
  if (request.path_count > 0 && !request.path_states)
    throw Error("render_png " + in_quotes(path) + ": path states are NULL");

  // The height of each original column: 1 + z of its highest blocked voxel, 0 when empty.
  std::vector<uint32_t> top(size_t{map_x_} * map_y_, 0);
  map_free_.for_each_clear([&](size_t voxel) {
    const size_t column = voxel % (size_t{map_x_} * map_y_);
    const uint32_t z = static_cast<uint32_t>(voxel / (size_t{map_x_} * map_y_));
    top[column] = std::max(top[column], z + 1);
  });

  const int64_t grid_w = size_x_, grid_h = size_y_;
  const int64_t longest = std::max(grid_w, grid_h);
  int64_t image_w = grid_w, image_h = grid_h;
  if (longest > png_max_size_) {
    image_w = std::max<int64_t>(1, grid_w * png_max_size_ / longest);
    image_h = std::max<int64_t>(1, grid_h * png_max_size_ / longest);
  }
  const int64_t image_longest = std::max(image_w, image_h);
  auto pixel_x = [&](int32_t x) { return int64_t{x} * image_w / grid_w; };
  auto pixel_y = [&](int32_t y) { return int64_t{y} * image_h / grid_h; };

  Canvas canvas(image_w, image_h);
  for (int64_t py = 0; py < image_h; ++py) {
    const uint32_t oy = static_cast<uint32_t>(py * grid_h / image_h) / scale_;
    for (int64_t px = 0; px < image_w; ++px) {
      const uint32_t ox = static_cast<uint32_t>(px * grid_w / image_w) / scale_;
      const uint32_t height = top[size_t{oy} * map_x_ + ox];
      if (height == 0) {
        canvas.set(px, py, kEmptyColumn);
        continue;
      }
      const int64_t span = map_z_ > 1 ? map_z_ - 1 : 1;
      const uint8_t shade =
          static_cast<uint8_t>(kLowest - (kLowest - kHighest) * int64_t{height - 1} / span);
      canvas.set(px, py, Rgb{shade, shade, shade});
    }
  }
  for (uint32_t i = 0; i < request.expanded_count; ++i) {
    const int32_t* s = request.expanded_states + 3 * static_cast<size_t>(i);
    canvas.set(pixel_x(s[0]), pixel_y(s[1]), kQueueColors[request.expanded_queue[i] % 8]);
  }
  const int64_t path_radius = std::max<int64_t>(1, image_longest / 300);
  for (uint32_t i = 0; i + 1 < request.path_count; ++i) {
    const int32_t* a = request.path_states + 3 * static_cast<size_t>(i);
    const int32_t* b = a + 3;
    canvas.line(pixel_x(a[0]), pixel_y(a[1]), pixel_x(b[0]), pixel_y(b[1]), path_radius, kPath);
  }
  if (request.path_count == 1)
    canvas.disc(pixel_x(request.path_states[0]), pixel_y(request.path_states[1]), path_radius,
                kPath);
  if (has_problem_) {
    const int64_t half = std::max<int64_t>(2, image_longest / 120);
    canvas.square(pixel_x(start_[0]), pixel_y(start_[1]), half, kStart);
    canvas.square(pixel_x(goal_[0]), pixel_y(goal_[1]), half, kGoal);
  }

  // The simplified API keeps libpng's setjmp/longjmp error handling inside libpng, so no
  // longjmp ever crosses these C++ frames.
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(image_w);
  image.height = static_cast<png_uint_32>(image_h);
  image.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_file(&image, path.c_str(), 0, canvas.data(), 0, nullptr);
  const std::string message = image.message;
  png_image_free(&image);
  if (!ok) throw Error("cannot write PNG file " + in_quotes(path) + ": " + message);
}

}  // namespace mra::grid3d
