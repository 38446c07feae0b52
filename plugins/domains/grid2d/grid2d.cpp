#include "grid2d.hpp"

#include "grid_common/picture.hpp"
#include "grid_common/problems.hpp"
#include "grid_common/resolutions.hpp"
#include "grid_common/text.hpp"

#include <algorithm>
#include <random>
#include <string_view>

namespace mra::grid2d {

using grid_common::char_text;
using grid_common::in_quotes;
using grid_common::line_prefix;
using grid_common::Lines;
using grid_common::parse_integer;
using grid_common::parse_real;
using grid_common::path_text;
using grid_common::trim;
using mra::sdk::Config;
using mra::sdk::Error;
using mra::sdk::Host;
using mra::sdk::Problem;
using mra::sdk::saturating_mul;

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

std::string point_text(long long x, long long y) {
  return "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

std::string dims_text(uint64_t w, uint64_t h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

uint64_t saturating_add(uint64_t a, uint64_t b) { return b > UINT64_MAX - a ? UINT64_MAX : a + b; }

// The bytes of a Bitset of `bits` bits.
uint64_t bitset_bytes(uint64_t bits) { return (bits + 63) / 64 * 8; }

// Fields separated by single tabs, as Moving AI writes them.
void split_tabs(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  size_t begin = 0;
  for (;;) {
    const size_t tab = line.find('\t', begin);
    fields.push_back(line.substr(begin, tab == std::string_view::npos ? tab : tab - begin));
    if (tab == std::string_view::npos) break;
    begin = tab + 1;
  }
}

}  // namespace

// ---- Construction ------------------------------------------------------------------------------

Grid2D::Grid2D(const Config& config, const Host& host) : host_(host) {
  config.reject_unknown_keys({"map", "resolutions", "scale", "size", "png_max_size"});
  grid_common::parse_resolutions(config, "[1, 7, 21]", kMaxSide, resolutions_, resolution_names_);
  png_max_size_ = grid_common::parse_png_max_size(config, 2048);
  const Config map = config.require("map");
  map_path_ = map.as_path();
  read_map(map);
  parse_upscaling(config);
  check_fixed_memory(config);
  build_levels();
  continuous_ = {{0.0, 0.0}, {double(width_), double(height_)}, {0, 0}, 0.0};
}

const std::vector<std::string>& Grid2D::heuristic_names() const {
  static const std::vector<std::string> kNames = {"octile"};
  return kNames;
}

void Grid2D::read_map(const Config& map_key) {
  const std::string text = grid_common::read_data_file(map_key, host_);
  const std::string& path = map_path_;
  const std::string where = line_prefix("map", path);
  Lines lines(text);
  std::string_view line;
  auto next_header = [&](const char* expected) {
    if (!lines.next(line))
      throw Error(where + std::to_string(lines.number() + 1) + ": expected '" + expected +
                  "', got end of file");
    return trim(line);
  };
  auto fail_header = [&](const char* expected, std::string_view got) {
    throw Error(where + std::to_string(lines.number()) + ": expected '" + expected + "', got " +
                in_quotes(got));
  };
  auto read_size = [&](const char* name, const char* expected) -> uint32_t {
    const std::string_view header = next_header(expected);
    const size_t space = header.find_first_of(" \t");
    if (space == std::string_view::npos || header.substr(0, space) != name)
      fail_header(expected, header);
    const std::string_view value = trim(header.substr(space));
    long long v = 0;
    if (!parse_integer(value, v) || v < 1)
      throw Error(where + std::to_string(lines.number()) + ": " + name +
                  " must be a positive integer, got " + in_quotes(value));
    if (v > kMaxSide)
      throw Error(where + std::to_string(lines.number()) + ": " + name + " " + std::string(value) +
                  " exceeds the largest grid side " + std::to_string(kMaxSide));
    return static_cast<uint32_t>(v);
  };

  std::string_view header = next_header("type octile");
  if (header != "type octile") fail_header("type octile", header);
  map_height_ = read_size("height", "height <H>");
  map_width_ = read_size("width", "width <W>");
  // Both sides are below 2^31: the product cannot wrap.
  const uint64_t cells = uint64_t{map_width_} * map_height_;
  if (cells > kMaxMapCells)
    throw Error(where + std::to_string(lines.number()) + ": a " +
                dims_text(map_width_, map_height_) + " map has more than " +
                std::to_string(kMaxMapCells) + " cells");
  host_.check_budget(bitset_bytes(cells), "a " + dims_text(map_width_, map_height_) + " map",
                     map_key);
  header = next_header("map");
  if (header != "map") fail_header("map", header);

  // The bitset grows with the rows actually read, never from the header alone: a header that
  // promises 65536 rows costs nothing until they come.
  size_t rows = 0;
  // Blank lines count as rows only once a later non-blank line follows; a trailing blank line
  // is a file ending, not a short row.
  size_t pending_blank = 0;
  auto check_row = [&](std::string_view row, size_t row_line) {
    if (rows >= map_height_) {
      ++rows;
      return;
    }
    if (row.size() != map_width_)
      throw Error(where + std::to_string(row_line) + ": row " + std::to_string(rows + 1) + " has " +
                  std::to_string(row.size()) + " characters, expected " +
                  std::to_string(map_width_));
    const size_t base = rows * map_width_;
    map_free_.resize(base + map_width_);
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
  while (lines.next(line)) {
    if (line.empty()) {
      ++pending_blank;
      continue;
    }
    for (; pending_blank > 0; --pending_blank)
      check_row(std::string_view(), lines.number() - pending_blank);
    if (rows >= map_height_ && first_extra_line == 0) first_extra_line = lines.number();
    check_row(line, lines.number());
  }
  if (rows != map_height_) {
    const size_t report_line = rows > map_height_ ? first_extra_line : lines.number() + 1;
    throw Error(where + std::to_string(report_line) + ": expected " + std::to_string(map_height_) +
                " rows, found " + std::to_string(rows));
  }
}

void Grid2D::parse_upscaling(const Config& config) {
  width_ = map_width_;
  height_ = map_height_;
  const Config scale_at = config.get("scale"), size_at = config.get("size");
  if (!scale_at.is_null() && !size_at.is_null())
    size_at.fail("'scale' and 'size' are mutually exclusive");
  if (!scale_at.is_null()) {
    const long long scale = scale_at.as_int();
    if (scale < 1) scale_at.fail("expected an integer >= 1, got " + std::to_string(scale));
    if (scale > kMaxSide || scale * std::max(map_width_, map_height_) > kMaxSide)
      scale_at.fail(std::to_string(scale) + " makes a side longer than " +
                    std::to_string(kMaxSide));
    width_ = static_cast<uint32_t>(scale * map_width_);
    height_ = static_cast<uint32_t>(scale * map_height_);
  } else if (!size_at.is_null()) {
    if (!size_at.is_sequence() || size_at.size() != 2)
      size_at.fail("expected [W, H], such as [10000, 10000]");
    const long long w = size_at.at(0).as_int();
    const long long h = size_at.at(1).as_int();
    if (w < map_width_ || h < map_height_)
      size_at.fail(std::to_string(w) + "x" + std::to_string(h) + " is smaller than the map's " +
                   dims_text(map_width_, map_height_) + " (only upscaling is supported)");
    if (w > kMaxSide || h > kMaxSide)
      size_at.fail(std::to_string(w) + "x" + std::to_string(h) + " has a side longer than " +
                   std::to_string(kMaxSide));
    width_ = static_cast<uint32_t>(w);
    height_ = static_cast<uint32_t>(h);
  }
}

void Grid2D::check_fixed_memory(const Config& config) const {
  // What build_levels allocates, counted before it does: the upscaling tables (one entry per
  // finest row or column, plus the rows' original indices while building), the blocked-cell
  // prefix sums over the original map, and a bitset per coarse level.
  const uint64_t map_bytes = bitset_bytes(uint64_t{map_width_} * map_height_);
  const uint64_t tables =
      uint64_t{width_} * sizeof(uint32_t) + uint64_t{height_} * (sizeof(size_t) + sizeof(uint32_t));
  uint64_t levels = 0;
  if (resolutions_.size() > 1)
    levels = (uint64_t{map_width_} + 1) * (uint64_t{map_height_} + 1) * sizeof(uint32_t);
  for (size_t j = 1; j < resolutions_.size(); ++j) {
    const uint64_t k = static_cast<uint64_t>(resolutions_[j]);
    const uint64_t cells = (width_ / k) * (height_ / k);  // each factor is below 2^31
    if (cells > kMaxLevelCells)
      config.get("resolutions")
          .fail("resolution " + std::to_string(k) + " on the " + dims_text(width_, height_) +
                " finest grid has " + dims_text(width_ / k, height_ / k) +
                " cells, more than the " + std::to_string(kMaxLevelCells) +
                " a level may hold; drop the small resolution or upscale less");
    levels = saturating_add(levels, bitset_bytes(cells));
  }
  const uint64_t total = saturating_add(saturating_add(map_bytes, tables), levels);
  // The key to change: the upscaling when there is one, else the levels, else the map itself.
  const char* culprit = upscaled()                ? (config.has("size") ? "size" : "scale")
                        : resolutions_.size() > 1 ? "resolutions"
                                                  : "map";
  const Config key = config.get(culprit);
  host_.check_budget(total,
                     "the " + dims_text(width_, height_) + " finest grid (upscaling tables " +
                         Host::human_bytes(tables) + ", coarse levels " +
                         Host::human_bytes(levels) + ", map " + Host::human_bytes(map_bytes) + ")",
                     key);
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

void Grid2D::check_point(const long long* c, const char* name, const Config& at) const {
  if (c[0] < 0 || c[1] < 0 || c[0] >= width_ || c[1] >= height_)
    at.fail(std::string(name) + " " + point_text(c[0], c[1]) + " is outside the " +
            dims_text(width_, height_) + " grid");
  if (!is_free(static_cast<int32_t>(c[0]), static_cast<int32_t>(c[1])))
    at.fail(std::string(name) + " " + point_text(c[0], c[1]) + " is blocked");
}

void Grid2D::set_problem(const Problem& problem) {
  auto check = [&](const char* name, const std::vector<int32_t>& s) {
    if (s.size() != 2)
      throw Error(std::string(name) + ": expected 2 state words, got " + std::to_string(s.size()));
    const uint32_t ux = static_cast<uint32_t>(s[0]), uy = static_cast<uint32_t>(s[1]);
    if (ux >= width_ || uy >= height_)
      throw Error(std::string(name) + " " + point_text(s[0], s[1]) + " is outside the " +
                  dims_text(width_, height_) + " grid");
    if (!is_free(s[0], s[1]))
      throw Error(std::string(name) + " " + point_text(s[0], s[1]) + " is blocked");
  };
  check("start", problem.start);
  check("goal", problem.goal);
  start_x_ = problem.start[0];
  start_y_ = problem.start[1];
  goal_x_ = problem.goal[0];
  goal_y_ = problem.goal[1];
  has_problem_ = true;
}

std::vector<Problem> Grid2D::load_problems(const Config& problems) {
  const std::string kind = grid_common::problem_kind(problems);
  if (kind == "random") return load_random(problems);
  if (kind == "scenario") return load_scenario(problems);
  return load_list(problems);
}

void Grid2D::ensure_components(const Config& problems) {
  if (!components_.empty()) return;
  const uint32_t w = map_width_, h = map_height_;
  const uint64_t bytes = uint64_t{w} * h * sizeof(uint32_t);
  // The labels are a fixed cost of the run like the map: checked with it, named by the key
  // that asks for them.
  const Config connected = problems.get("connected");
  host_.check_budget(bytes + map_memory_bytes(),
                     "labelling the connected components of the " + std::to_string(w) + "x" +
                         std::to_string(h) + " map (connected: true is the default)",
                     connected.present() ? connected : problems);
  components_.assign(size_t{w} * h, 0);
  auto free_at = [&](int64_t x, int64_t y) {
    return x >= 0 && y >= 0 && x < w && y < h && map_free_.test(size_t(y) * w + size_t(x));
  };
  std::vector<uint32_t> frontier;
  uint32_t label = 0;
  for (size_t seed = 0; seed < components_.size(); ++seed) {
    if ((seed & 0xffff) == 0) host_.check_stop();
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
  const grid_common::RandomRequest request =
      grid_common::parse_random_request(problems, resolution_names_);
  const size_t level_index = request.level_index;
  const Level& level = levels_[level_index];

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
  grid_common::check_state_count(request, state_count);
  if (request.connected) ensure_components(problems);
  grid_common::check_problem_budget(static_cast<uint64_t>(request.count), problems.get("count"),
                                    host_, map_memory_bytes() + component_memory_bytes());

  auto draw = [&](std::mt19937_64& rng, int32_t* s) {
    if (level_index == 0) {
      s[0] = static_cast<int32_t>(grid_common::uniform_below(rng, width_));
      s[1] = static_cast<int32_t>(grid_common::uniform_below(rng, height_));
      return is_free(s[0], s[1]);
    }
    const uint64_t cx = grid_common::uniform_below(rng, level.cells_x);
    const uint64_t cy = grid_common::uniform_below(rng, level.cells_y);
    s[0] = static_cast<int32_t>(cx * level.size + level.half);
    s[1] = static_cast<int32_t>(cy * level.size + level.half);
    return level.free_cells.test(cy * level.cells_x + cx);
  };
  return grid_common::draw_problems<2>(
      request, host_, draw, [&](const int32_t* s) { return component_of(s[0], s[1]); },
      [](const int32_t* s, const int32_t* g) { return octile_distance(s[0], s[1], g[0], g[1]); });
}

std::vector<Problem> Grid2D::load_scenario(const Config& problems) {
  const grid_common::ScenarioRequest request = grid_common::parse_scenario_request(problems);
  const std::string path = request.file.as_path();
  const std::string text = grid_common::read_data_file(request.file, host_);
  const std::string where = line_prefix("scenario", path);
  const bool finest = request.coordinates == grid_common::Coordinates::kFinest;
  // The grid the rows' coordinates are cells of.
  const uint32_t row_w = finest ? width_ : map_width_, row_h = finest ? height_ : map_height_;
  Lines lines(text);
  grid_common::read_scenario_version(lines, path);

  // Upscaled, a row's original cell becomes the block of finest cells it maps to; its centre is
  // the natural representative.
  auto block_centre = [](uint32_t original, uint32_t original_size, uint32_t finest_size) {
    const uint64_t lo = (uint64_t{original} * finest_size + original_size - 1) / original_size;
    const uint64_t hi =
        (uint64_t{original + 1} * finest_size + original_size - 1) / original_size - 1;
    return static_cast<int32_t>((lo + hi) / 2);
  };
  static const char* const kFieldNames[] = {"bucket", "map",     "width",
                                            "height", "start_x", "start_y",
                                            "goal_x", "goal_y",  "optimal_length"};

  std::vector<grid_common::ScenarioRow> rows;
  std::vector<std::string_view> fields;
  std::string_view line;
  while (lines.next(line)) {
    if (trim(line).empty()) continue;
    if ((rows.size() & 4095) == 0) {
      host_.check_stop();
      grid_common::check_problem_budget(rows.size(), request.file, host_, map_memory_bytes());
    }
    const std::string at = where + std::to_string(lines.number()) + ": ";
    split_tabs(line, fields);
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
    if (ints[2] != row_w || ints[3] != row_h) {
      if (finest)
        throw Error(at + "the row is for a " + dims_text(ints[2], ints[3]) +
                    " grid, but with coordinates: finest its cells are those of the " +
                    dims_text(width_, height_) + " finest grid");
      throw Error(at + "the row is for a " + dims_text(ints[2], ints[3]) + " map, but map " +
                  path_text(map_path_) + " is " + dims_text(map_width_, map_height_));
    }
    grid_common::ScenarioRow row;
    row.bucket = ints[0];
    for (int end = 0; end < 2; ++end) {
      const long long x = ints[4 + 2 * end], y = ints[5 + 2 * end];
      const char* name = end == 0 ? "start" : "goal";
      if (x < 0 || y < 0 || x >= row_w || y >= row_h)
        throw Error(at + name + " " + point_text(x, y) + " is outside the " +
                    dims_text(row_w, row_h) + (finest ? " finest grid" : " map"));
      const bool free =
          finest ? is_free(static_cast<int32_t>(x), static_cast<int32_t>(y))
                 : map_free_.test(static_cast<size_t>(y) * map_width_ + static_cast<size_t>(x));
      if (!free)
        throw Error(at + name + " " + point_text(x, y) + " is blocked in map " +
                    path_text(map_path_));
      std::vector<int32_t> state = {static_cast<int32_t>(x), static_cast<int32_t>(y)};
      if (upscaled() && !finest)
        state = {block_centre(static_cast<uint32_t>(x), map_width_, width_),
                 block_centre(static_cast<uint32_t>(y), map_height_, height_)};
      (end == 0 ? row.problem.start : row.problem.goal) = state;
    }
    // Upscaled, a row of the original map's optimum is no longer the optimum of the finer grid;
    // a row in finest coordinates was written for that grid.
    row.problem.reference_cost = upscaled() && !finest ? -1.0 : optimal;
    rows.push_back(std::move(row));
  }
  return grid_common::select_scenario_rows(rows, request, host_, map_memory_bytes());
}

std::vector<Problem> Grid2D::load_list(const Config& problems) {
  return grid_common::load_problem_list<2>(
      problems, host_, map_memory_bytes(),
      [&](const long long* c, const char* name, const Config& at) { check_point(c, name, at); });
}

std::string Grid2D::state_to_text(const int32_t* state) const {
  return point_text(state[0], state[1]);
}

// ---- Pictures ----------------------------------------------------------------------------------

namespace {

constexpr grid_common::Rgb kFree = {255, 255, 255};
constexpr grid_common::Rgb kBlocked = {64, 64, 64};

}  // namespace

void Grid2D::render_png(const mra_render_request& request) const {
  grid_common::Picture picture(request, width_, height_, png_max_size_);
  picture.paint_grid([&](int32_t x, int32_t y) { return is_free(x, y) ? kFree : kBlocked; });
  const int32_t start[2] = {start_x_, start_y_}, goal[2] = {goal_x_, goal_y_};
  picture.draw_search(2, has_problem_ ? start : nullptr, goal);
  picture.write();
}

}  // namespace mra::grid2d
