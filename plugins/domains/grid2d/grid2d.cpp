#include "grid2d.hpp"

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

namespace mra::grid2d {

using mra::sdk::Config;
using mra::sdk::Error;
using mra::sdk::Problem;

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
// The prefix sums that build the coarse levels count blocked cells in uint32.
constexpr uint64_t kMaxMapCells = std::numeric_limits<uint32_t>::max();
// Bounds rejection sampling: a map whose chosen space is nearly empty fails in well under a
// second instead of spinning.
constexpr uint64_t kMaxDrawsPerProblem = 1000000;
constexpr long long kMaxRandomProblems = 10000000;
// The RGB buffer of a picture is 3 * side^2 bytes; 16384 is already 768 MB.
constexpr long long kMaxPngSide = 16384;

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

std::string point_text(long long x, long long y) {
  return "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

void strip_line_end(std::string& line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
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

std::string char_text(char c) {
  const unsigned char u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7f) return std::string("'") + c + "'";
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "0x%02x", u);
  return buffer;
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

}  // namespace

size_t Bitset::count() const {
  size_t n = 0;
  for (uint64_t w : words_) n += static_cast<size_t>(__builtin_popcountll(w));
  return n;
}

// ---- Construction ------------------------------------------------------------------------------

Grid2D::Grid2D(const Config& config) {
  config.reject_unknown_keys({"map", "resolutions", "scale", "size", "png_max_size"});
  parse_resolutions(config);
  png_max_size_ = config.get_int("png_max_size", 2048);
  if (png_max_size_ < 1 || png_max_size_ > kMaxPngSide)
    throw Error("key 'png_max_size': expected an integer in [1, " + std::to_string(kMaxPngSide) +
                "], got " + std::to_string(png_max_size_));
  map_path_ = config.require_path("map");
  read_map(map_path_);
  parse_upscaling(config);
  build_levels();
}

void Grid2D::parse_resolutions(const Config& config) {
  std::vector<long long> values = {1};
  if (config.has("resolutions")) values = config.get_int_list("resolutions");
  const std::string key = "key 'resolutions': ";
  if (values.empty()) throw Error(key + "expected a list such as '1,7,21', got nothing");
  if (values.size() > MRA_MAX_RESOLUTIONS)
    throw Error(key + "at most " + std::to_string(MRA_MAX_RESOLUTIONS) + " resolutions, got " +
                std::to_string(values.size()));
  for (size_t i = 0; i < values.size(); ++i) {
    const long long v = values[i];
    // Odd sizes give every cell a centre cell; nesting makes coarse states coincide with fine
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

void Grid2D::read_map(const std::string& path) {
  std::error_code ignored;
  std::ifstream in(path, std::ios::binary);
  // A directory opens fine as a stream and then reads as an empty file; say what it is.
  if (!in || std::filesystem::is_directory(path, ignored))
    throw Error("cannot open map file " + in_quotes(path));
  const std::string where = "map file " + in_quotes(path) + ", line ";
  size_t line_number = 0;
  std::string line;
  auto next_header = [&](const char* expected) {
    ++line_number;
    if (!std::getline(in, line))
      throw Error(where + std::to_string(line_number) + ": expected '" + expected +
                  "', got end of file");
    strip_line_end(line);
    return trim(line);
  };
  auto fail_header = [&](const char* expected, const std::string& got) {
    throw Error(where + std::to_string(line_number) + ": expected '" + expected + "', got " +
                in_quotes(got));
  };
  auto read_size = [&](const char* name, const char* expected) -> uint32_t {
    const std::string text = next_header(expected);
    const size_t space = text.find_first_of(" \t");
    if (space == std::string::npos || text.substr(0, space) != name) fail_header(expected, text);
    const std::string value = trim(text.substr(space));
    long long v = 0;
    if (!parse_integer(value, v) || v < 1)
      throw Error(where + std::to_string(line_number) + ": " + name +
                  " must be a positive integer, got " + in_quotes(value));
    if (v > kMaxSide)
      throw Error(where + std::to_string(line_number) + ": " + name + " " + value +
                  " exceeds the largest grid side " + std::to_string(kMaxSide));
    return static_cast<uint32_t>(v);
  };

  std::string text = next_header("type octile");
  if (text != "type octile") fail_header("type octile", text);
  map_height_ = read_size("height", "height <H>");
  map_width_ = read_size("width", "width <W>");
  if (static_cast<uint64_t>(map_width_) * map_height_ > kMaxMapCells)
    throw Error(where + std::to_string(line_number) + ": a " + std::to_string(map_width_) + "x" +
                std::to_string(map_height_) + " map has more than " + std::to_string(kMaxMapCells) +
                " cells");
  text = next_header("map");
  if (text != "map") fail_header("map", text);

  map_free_ = Bitset(static_cast<size_t>(map_width_) * map_height_);
  size_t rows = 0;
  // Blank lines count as rows only once a later non-blank line follows; a trailing blank line
  // is a file ending, not a short row.
  size_t pending_blank = 0;
  auto check_row = [&](const std::string& row, size_t row_line) {
    if (rows >= map_height_) {
      ++rows;
      return;
    }
    if (row.size() != map_width_)
      throw Error(where + std::to_string(row_line) + ": row " + std::to_string(rows + 1) + " has " +
                  std::to_string(row.size()) + " characters, expected " +
                  std::to_string(map_width_));
    const size_t base = rows * map_width_;
    for (size_t x = 0; x < row.size(); ++x) {
      const char c = row[x];
      if (c == '.' || c == 'G' || c == 'S')
        map_free_.set(base + x);
      else if (c != '@' && c != 'O' && c != 'T' && c != 'W')
        throw Error(where + std::to_string(row_line) + ", column " + std::to_string(x + 1) +
                    ": unknown character " + char_text(c));
    }
    ++rows;
  };
  size_t first_extra_line = 0;
  while (std::getline(in, line)) {
    ++line_number;
    strip_line_end(line);
    if (line.empty()) {
      ++pending_blank;
      continue;
    }
    for (; pending_blank > 0; --pending_blank)
      check_row(std::string(), line_number - pending_blank);
    if (rows >= map_height_ && first_extra_line == 0) first_extra_line = line_number;
    check_row(line, line_number);
  }
  if (in.bad()) throw Error("cannot read map file " + in_quotes(path));
  if (rows != map_height_) {
    const size_t report_line = rows > map_height_ ? first_extra_line : line_number + 1;
    throw Error(where + std::to_string(report_line) + ": expected " + std::to_string(map_height_) +
                " rows, found " + std::to_string(rows));
  }
}

void Grid2D::parse_upscaling(const Config& config) {
  width_ = map_width_;
  height_ = map_height_;
  const bool has_scale = config.has("scale"), has_size = config.has("size");
  if (has_scale && has_size) throw Error("keys 'scale' and 'size' are mutually exclusive");
  if (has_scale) {
    const long long scale = config.get_int("scale", 1);
    if (scale < 1)
      throw Error("key 'scale': expected an integer >= 1, got " + std::to_string(scale));
    if (scale > kMaxSide || scale * std::max(map_width_, map_height_) > kMaxSide)
      throw Error("key 'scale': " + std::to_string(scale) + " makes a side longer than " +
                  std::to_string(kMaxSide));
    width_ = static_cast<uint32_t>(scale * map_width_);
    height_ = static_cast<uint32_t>(scale * map_height_);
  } else if (has_size) {
    const std::string& text = config.require("size");
    const std::vector<std::string> items = Config::split_list(text);
    if (items.size() != 2) throw Error("key 'size': expected 'W,H', got " + in_quotes(text));
    const long long w = Config::parse_int("size", items[0]);
    const long long h = Config::parse_int("size", items[1]);
    if (w < map_width_ || h < map_height_)
      throw Error("key 'size': " + std::to_string(w) + "x" + std::to_string(h) +
                  " is smaller than the map's " + std::to_string(map_width_) + "x" +
                  std::to_string(map_height_) + " (only upscaling is supported)");
    if (w > kMaxSide || h > kMaxSide)
      throw Error("key 'size': " + std::to_string(w) + "x" + std::to_string(h) +
                  " has a side longer than " + std::to_string(kMaxSide));
    width_ = static_cast<uint32_t>(w);
    height_ = static_cast<uint32_t>(h);
  }
}

void Grid2D::build_levels() {
  col_of_.resize(width_);
  for (uint32_t x = 0; x < width_; ++x)
    col_of_[x] = static_cast<uint32_t>(uint64_t{x} * map_width_ / width_);
  std::vector<uint32_t> row_of(height_);
  row_base_.resize(height_);
  for (uint32_t y = 0; y < height_; ++y) {
    row_of[y] = static_cast<uint32_t>(uint64_t{y} * map_height_ / height_);
    row_base_[y] = static_cast<size_t>(row_of[y]) * map_width_;
  }

  levels_.resize(resolutions_.size());
  levels_[0].cells_x = width_;
  levels_[0].cells_y = height_;
  levels_[0].diagonal_cost = kSqrt2;
  if (resolutions_.size() == 1) return;

  // Blocked-cell counts over the original map, (W + 1) x (H + 1), so that "is this k x k cell
  // wholly free" is four lookups. Upscaling maps a finest rectangle onto a contiguous original
  // rectangle, so the same table serves every level; it is freed on return.
  const size_t stride = size_t{map_width_} + 1;
  std::vector<uint32_t> blocked(stride * (size_t{map_height_} + 1), 0);
  for (uint32_t oy = 0; oy < map_height_; ++oy) {
    uint32_t row_sum = 0;
    for (uint32_t ox = 0; ox < map_width_; ++ox) {
      row_sum += map_free_.test(size_t{oy} * map_width_ + ox) ? 0u : 1u;
      blocked[(oy + 1) * stride + ox + 1] = blocked[oy * stride + ox + 1] + row_sum;
    }
  }
  for (size_t j = 1; j < resolutions_.size(); ++j) {
    Level& level = levels_[j];
    const uint32_t k = static_cast<uint32_t>(resolutions_[j]);
    level.size = k;
    level.half = k / 2;
    level.cells_x = width_ / k;
    level.cells_y = height_ / k;
    level.straight_cost = k;
    level.diagonal_cost = k * kSqrt2;
    level.free_cells = Bitset(size_t{level.cells_x} * level.cells_y);
    for (uint32_t cy = 0; cy < level.cells_y; ++cy) {
      const size_t top = row_of[cy * k], bottom = size_t{row_of[cy * k + k - 1]} + 1;
      for (uint32_t cx = 0; cx < level.cells_x; ++cx) {
        const size_t left = col_of_[cx * k], right = size_t{col_of_[cx * k + k - 1]} + 1;
        // Unsigned wrap-around cancels out: the true count is never negative.
        const uint32_t count = blocked[bottom * stride + right] - blocked[top * stride + right] -
                               blocked[bottom * stride + left] + blocked[top * stride + left];
        if (count == 0) level.free_cells.set(size_t{cy} * level.cells_x + cx);
      }
    }
  }
}

// ---- Problems ----------------------------------------------------------------------------------

void Grid2D::set_problem(const int32_t* start, const int32_t* goal) {
  auto check = [&](const char* name, const int32_t* s) {
    const uint32_t ux = static_cast<uint32_t>(s[0]), uy = static_cast<uint32_t>(s[1]);
    if (ux >= width_ || uy >= height_)
      throw Error(std::string(name) + " " + point_text(s[0], s[1]) + " is outside the " +
                  std::to_string(width_) + "x" + std::to_string(height_) + " grid");
    if (!is_free(s[0], s[1]))
      throw Error(std::string(name) + " " + point_text(s[0], s[1]) + " is blocked");
  };
  check("start", start);
  check("goal", goal);
  start_x_ = start[0];
  start_y_ = start[1];
  goal_x_ = goal[0];
  goal_y_ = goal[1];
  has_problem_ = true;
}

std::vector<Problem> Grid2D::load_problems(const Config& problems) {
  const std::string& kind = problems.require("kind");
  if (kind == "random") return load_random(problems);
  if (kind == "scenario") return load_scenario(problems);
  throw Error("key 'kind': expected 'random' or 'scenario', got " + in_quotes(kind));
}

void Grid2D::ensure_components() {
  if (!components_.empty()) return;
  const uint32_t w = map_width_, h = map_height_;
  components_.assign(size_t{w} * h, 0);
  auto free_at = [&](int64_t x, int64_t y) {
    return x >= 0 && y >= 0 && x < w && y < h && map_free_.test(size_t(y) * w + size_t(x));
  };
  std::vector<uint32_t> frontier;
  uint32_t label = 0;
  for (size_t seed = 0; seed < components_.size(); ++seed) {
    if (components_[seed] != 0 || !map_free_.test(seed)) continue;
    ++label;
    components_[seed] = label;
    frontier.assign(1, static_cast<uint32_t>(seed));
    while (!frontier.empty()) {
      const uint32_t cell = frontier.back();
      frontier.pop_back();
      const int64_t x = cell % w, y = cell / w;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || !free_at(x + dx, y + dy)) continue;
          // The same no-corner-cutting rule as expand, or labels would join rooms that touch
          // only at a corner.
          if (dx != 0 && dy != 0 && !(free_at(x + dx, y) && free_at(x, y + dy))) continue;
          const size_t next = size_t(y + dy) * w + size_t(x + dx);
          if (components_[next] != 0) continue;
          components_[next] = label;
          frontier.push_back(static_cast<uint32_t>(next));
        }
      }
    }
  }
}

std::vector<Problem> Grid2D::load_random(const Config& problems) {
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

  uint64_t state_count = 0;
  if (level_index == 0) {
    std::vector<uint64_t> col_width(map_width_, 0), row_height(map_height_, 0);
    for (uint32_t x = 0; x < width_; ++x) ++col_width[col_of_[x]];
    for (uint32_t y = 0; y < height_; ++y) ++row_height[row_base_[y] / map_width_];
    for (uint32_t oy = 0; oy < map_height_; ++oy)
      for (uint32_t ox = 0; ox < map_width_; ++ox)
        if (map_free_.test(size_t{oy} * map_width_ + ox))
          state_count += col_width[ox] * row_height[oy];
  } else {
    state_count = level.free_cells.count();
  }
  if (state_count < 2)
    throw Error("kind random: " + space_name + " has " + std::to_string(state_count) +
                " free states, too few for a start and a different goal");
  if (connected) ensure_components();

  std::mt19937_64 rng(static_cast<uint64_t>(seed));
  auto draw = [&](int32_t& x, int32_t& y) {
    if (level_index == 0) {
      x = static_cast<int32_t>(uniform_below(rng, width_));
      y = static_cast<int32_t>(uniform_below(rng, height_));
      return is_free(x, y);
    }
    const uint64_t cx = uniform_below(rng, level.cells_x);
    const uint64_t cy = uniform_below(rng, level.cells_y);
    x = static_cast<int32_t>(cx * level.size + level.half);
    y = static_cast<int32_t>(cy * level.size + level.half);
    return level.free_cells.test(cy * level.cells_x + cx);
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
    int32_t sx, sy, gx, gy;
    for (;;) {
      do {
        if (++draws > kMaxDrawsPerProblem) give_up();
      } while (!draw(sx, sy));
      do {
        if (++draws > kMaxDrawsPerProblem) give_up();
      } while (!draw(gx, gy));
      if (sx == gx && sy == gy) continue;
      if (connected && component_of(sx, sy) != component_of(gx, gy)) continue;
      if (octile_distance(sx, sy, gx, gy) < min_distance) continue;
      break;
    }
    out.push_back(Problem{{sx, sy}, {gx, gy}, -1.0});
  }
  return out;
}

std::vector<Problem> Grid2D::load_scenario(const Config& problems) {
  problems.reject_unknown_keys({"kind", "file", "first", "count"});
  const std::string path = problems.require_path("file");
  const long long first = problems.get_int("first", 0);
  if (first < 0) throw Error("key 'first': expected an integer >= 0, got " + std::to_string(first));
  const bool has_count = problems.has("count");
  const long long count_key = problems.get_int("count", 0);
  if (has_count && count_key < 1)
    throw Error("key 'count': expected an integer >= 1, got " + std::to_string(count_key));

  std::error_code ignored;
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path, ignored))
    throw Error("cannot open scenario file " + in_quotes(path));
  const std::string where = "scenario file " + in_quotes(path) + ", line ";
  std::string line;
  size_t line_number = 1;
  if (!std::getline(in, line)) throw Error(where + "1: expected 'version 1', got end of file");
  strip_line_end(line);
  const std::string version = trim(line);
  if (version != "version 1" && version != "version 1.0")
    throw Error(where + "1: expected 'version 1', got " + in_quotes(version));

  // Upscaled, a scenario's original cell becomes the block of finest cells it maps to; its
  // centre is the natural representative.
  auto block_centre = [](uint32_t original, uint32_t original_size, uint32_t finest_size) {
    const uint64_t lo = (uint64_t{original} * finest_size + original_size - 1) / original_size;
    const uint64_t hi =
        (uint64_t{original + 1} * finest_size + original_size - 1) / original_size - 1;
    return static_cast<int32_t>((lo + hi) / 2);
  };
  static const char* const kFieldNames[] = {"bucket", "map",     "width",
                                            "height", "start_x", "start_y",
                                            "goal_x", "goal_y",  "optimal_length"};

  std::vector<Problem> rows;
  while (std::getline(in, line)) {
    ++line_number;
    strip_line_end(line);
    if (trim(line).empty()) continue;
    const std::string at = where + std::to_string(line_number) + ": ";
    std::vector<std::string> fields;
    size_t begin = 0;
    for (;;) {
      const size_t tab = line.find('\t', begin);
      fields.push_back(line.substr(begin, tab == std::string::npos ? tab : tab - begin));
      if (tab == std::string::npos) break;
      begin = tab + 1;
    }
    if (fields.size() != 9)
      throw Error(at + "expected 9 tab-separated fields, got " + std::to_string(fields.size()));
    long long ints[9] = {};
    for (int f : {0, 2, 3, 4, 5, 6, 7})
      if (!parse_integer(fields[f], ints[f]))
        throw Error(at + "field '" + kFieldNames[f] +
                    "' is not an integer: " + in_quotes(fields[f]));
    double optimal = 0;
    if (!parse_real(fields[8], optimal) || optimal < 0)
      throw Error(at + "field 'optimal_length' is not a number >= 0: " + in_quotes(fields[8]));
    if (ints[2] != map_width_ || ints[3] != map_height_)
      throw Error(at + "the row is for a " + std::to_string(ints[2]) + "x" +
                  std::to_string(ints[3]) + " map, but map " + in_quotes(map_path_) + " is " +
                  std::to_string(map_width_) + "x" + std::to_string(map_height_));
    Problem problem;
    for (int end = 0; end < 2; ++end) {
      const long long x = ints[4 + 2 * end], y = ints[5 + 2 * end];
      const char* name = end == 0 ? "start" : "goal";
      if (x < 0 || y < 0 || x >= map_width_ || y >= map_height_)
        throw Error(at + name + " " + point_text(x, y) + " is outside the " +
                    std::to_string(map_width_) + "x" + std::to_string(map_height_) + " map");
      if (!map_free_.test(static_cast<size_t>(y) * map_width_ + static_cast<size_t>(x)))
        throw Error(at + name + " " + point_text(x, y) + " is blocked in map " +
                    in_quotes(map_path_));
      std::vector<int32_t> state = {static_cast<int32_t>(x), static_cast<int32_t>(y)};
      if (upscaled())
        state = {block_centre(static_cast<uint32_t>(x), map_width_, width_),
                 block_centre(static_cast<uint32_t>(y), map_height_, height_)};
      (end == 0 ? problem.start : problem.goal) = state;
    }
    // Upscaled, the row's optimum is no longer the optimum of the finer grid.
    problem.reference_cost = upscaled() ? -1.0 : optimal;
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

std::string Grid2D::state_to_text(const int32_t* state) const {
  return point_text(state[0], state[1]);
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

// Light, mutually distinct tints, so that expansions stay behind the saturated blue path and the
// green and red endpoints. Queue 0 (the anchor) gets the most neutral one.
constexpr Rgb kQueueColors[8] = {{250, 200, 90},  {120, 200, 250}, {170, 230, 130},
                                 {235, 150, 235}, {250, 140, 120}, {160, 160, 250},
                                 {120, 225, 210}, {205, 175, 125}};
constexpr Rgb kFree = {255, 255, 255};
constexpr Rgb kBlocked = {64, 64, 64};
constexpr Rgb kPath = {20, 60, 230};
constexpr Rgb kStart = {0, 170, 0};
constexpr Rgb kGoal = {220, 0, 0};

}  // namespace

void Grid2D::render_png(const mra_render_request& request) const {
  if (request.struct_size < sizeof(mra_render_request))
    throw Error("render_png: request struct_size " + std::to_string(request.struct_size) +
                " is smaller than " + std::to_string(sizeof(mra_render_request)));
  if (!request.path || !*request.path) throw Error("render_png: no output path");
  const std::string path = request.path;
  if (request.expanded_count > 0 && (!request.expanded_states || !request.expanded_queue))
    throw Error("render_png " + in_quotes(path) + ": expanded states or queues are NULL");
  if (request.path_count > 0 && !request.path_states)
    throw Error("render_png " + in_quotes(path) + ": path states are NULL");

  const int64_t grid_w = width_, grid_h = height_;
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
    const int32_t y = static_cast<int32_t>(py * grid_h / image_h);
    for (int64_t px = 0; px < image_w; ++px) {
      const int32_t x = static_cast<int32_t>(px * grid_w / image_w);
      canvas.set(px, py, is_free(x, y) ? kFree : kBlocked);
    }
  }
  for (uint32_t i = 0; i < request.expanded_count; ++i) {
    const int32_t* s = request.expanded_states + 2 * static_cast<size_t>(i);
    canvas.set(pixel_x(s[0]), pixel_y(s[1]), kQueueColors[request.expanded_queue[i] % 8]);
  }
  const int64_t path_radius = std::max<int64_t>(1, image_longest / 300);
  for (uint32_t i = 0; i + 1 < request.path_count; ++i) {
    const int32_t* a = request.path_states + 2 * static_cast<size_t>(i);
    const int32_t* b = a + 2;
    canvas.line(pixel_x(a[0]), pixel_y(a[1]), pixel_x(b[0]), pixel_y(b[1]), path_radius, kPath);
  }
  if (request.path_count == 1)
    canvas.disc(pixel_x(request.path_states[0]), pixel_y(request.path_states[1]), path_radius,
                kPath);
  if (has_problem_) {
    const int64_t half = std::max<int64_t>(2, image_longest / 120);
    canvas.square(pixel_x(start_x_), pixel_y(start_y_), half, kStart);
    canvas.square(pixel_x(goal_x_), pixel_y(goal_y_), half, kGoal);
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

}  // namespace mra::grid2d
