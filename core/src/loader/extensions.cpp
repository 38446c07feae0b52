#include <mra/loader/extensions.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdio>

namespace mra::loader {
namespace {

// Plugin text as one printable line: control bytes become \xNN, past `cap` bytes "...".
std::string printable(const char* text, size_t cap) {
  std::string out;
  for (size_t i = 0; text[i] != '\0'; ++i) {
    if (out.size() >= cap) return out + "...";
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += char(c);
    }
  }
  return out;
}

// The plugin's last_error, made printable.
std::string last_error(const AbiDomain& domain) {
  char buffer[1024] = {0};
  mra_error error{sizeof(mra_error), {buffer, sizeof(buffer)}, nullptr};
  domain.raw()->last_error(domain.raw(), &error);
  buffer[sizeof(buffer) - 1] = '\0';
  return printable(buffer, 400);
}

std::string number_text(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, result.ptr);
}

}  // namespace

std::string extension_failure(const AbiDomain& domain, const char* extension, const char* call,
                              mra_status status) {
  const std::string text = last_error(domain);
  return domain.name() + ": " + extension + " " + call + ": " +
         (text.empty() ? std::string(status_name(status)) : text);
}

std::string domain_id_text(const AbiDomain& domain) {
  return "domain '" + printable(domain.plugin().id().c_str(), 200) + "'";
}

// ---- ContinuousSpace ------------------------------------------------------------------------

std::unique_ptr<ContinuousSpace> ContinuousSpace::find(const AbiDomain& domain) {
  const mra_domain* raw = domain.raw();
  if (!raw->get_extension) return nullptr;
  auto* ext = static_cast<const mra_continuous_space_extension*>(
      raw->get_extension(raw, MRA_EXTENSION_CONTINUOUS_SPACE));
  if (!ext) return nullptr;
  const std::string prefix = domain.name() + ": " + MRA_EXTENSION_CONTINUOUS_SPACE + ": ";
  // The pointer is read only once struct_size is known to cover it.
#define MRA_CS_REQUIRE(fn)                                                                        \
  if (!covers(ext->struct_size, offsetof(mra_continuous_space_extension, fn), sizeof(ext->fn)) || \
      !ext->fn)                                                                                   \
    throw PluginError(prefix + "function '" #fn "' is missing (struct_size " +                    \
                      std::to_string(ext->struct_size) + ")");
  MRA_CS_REQUIRE(get_info)
  MRA_CS_REQUIRE(state_to_point)
  MRA_CS_REQUIRE(point_valid)
  MRA_CS_REQUIRE(motion_valid)
  MRA_CS_REQUIRE(motion_cost)
  MRA_CS_REQUIRE(get_goal)
  MRA_CS_REQUIRE(goal_distance)
  MRA_CS_REQUIRE(sample_goal)
#undef MRA_CS_REQUIRE
  std::unique_ptr<ContinuousSpace> space(new ContinuousSpace(domain, *ext));
  mra_continuous_info info{};
  info.struct_size = sizeof(info);
  const mra_status status = ext->get_info(raw, &info);
  if (status != MRA_OK) space->fail("get_info", status);
  if (info.dimension < 1 || info.dimension > MRA_CONTINUOUS_MAX_DIMENSION)
    space->bad_value("get_info", "dimension " + std::to_string(info.dimension) + " is not in 1.." +
                                     std::to_string(MRA_CONTINUOUS_MAX_DIMENSION));
  if (!info.lower || !info.upper || !info.wraps)
    space->bad_value("get_info", "lower, upper or wraps is NULL");
  for (uint32_t i = 0; i < info.dimension; ++i)
    if (!std::isfinite(info.lower[i]) || !std::isfinite(info.upper[i]) ||
        !(info.lower[i] < info.upper[i]))
      space->bad_value("get_info", "bounds of dimension " + std::to_string(i) + " are [" +
                                       number_text(info.lower[i]) + ", " +
                                       number_text(info.upper[i]) + "]");
  if (!std::isfinite(info.motion_resolution) || info.motion_resolution < 0)
    space->bad_value("get_info", "motion_resolution " + number_text(info.motion_resolution) +
                                     " is not finite and >= 0");
  space->lower_.assign(info.lower, info.lower + info.dimension);
  space->upper_.assign(info.upper, info.upper + info.dimension);
  space->wraps_.assign(info.wraps, info.wraps + info.dimension);
  for (uint8_t& w : space->wraps_) w = w ? 1 : 0;
  space->motion_resolution_ = info.motion_resolution;
  return space;
}

void ContinuousSpace::fail(const char* call, mra_status status) const {
  const std::string what = extension_failure(domain_, MRA_EXTENSION_CONTINUOUS_SPACE, call, status);
  if (status == MRA_ERROR_OUT_OF_MEMORY) throw PluginOutOfMemory(what);
  throw PluginError(what);
}

void ContinuousSpace::bad_value(const char* call, const std::string& what) const {
  throw PluginError(domain_.name() + ": " + MRA_EXTENSION_CONTINUOUS_SPACE + " " + call + ": " +
                    what);
}

std::vector<double> ContinuousSpace::point_of(const int32_t* state) const {
  std::vector<double> point(dimension());
  point_of(state, point.data());
  return point;
}

void ContinuousSpace::point_of(const int32_t* state, double* point) const {
  const mra_status status = ext_.state_to_point(domain_.raw(), state, point);
  if (status != MRA_OK) fail("state_to_point", status);
  for (uint32_t i = 0; i < dimension(); ++i)
    if (!std::isfinite(point[i]) || point[i] < lower_[i] || point[i] > upper_[i])
      bad_value("state_to_point", "state " + domain_.state_to_text(state) + " gave " +
                                      point_text(point) + ", outside the bounds");
}

bool ContinuousSpace::valid(const double* point) const {
  int32_t valid = 0;
  const mra_status status = ext_.point_valid(domain_.raw(), point, &valid);
  if (status != MRA_OK) fail("point_valid", status);
  return valid != 0;
}

bool ContinuousSpace::motion_valid(const double* from, const double* to) const {
  int32_t valid = 0;
  const mra_status status = ext_.motion_valid(domain_.raw(), from, to, &valid);
  if (status != MRA_OK) fail("motion_valid", status);
  return valid != 0;
}

double ContinuousSpace::motion_cost(const double* from, const double* to) const {
  double cost = -1;
  const mra_status status = ext_.motion_cost(domain_.raw(), from, to, &cost);
  if (status != MRA_OK) fail("motion_cost", status);
  if (!std::isfinite(cost) || cost < 0)
    bad_value("motion_cost", "the cost from " + point_text(from) + " to " + point_text(to) +
                                 " is " + number_text(cost) + ", not finite and >= 0");
  return cost;
}

ContinuousSpace::Goal ContinuousSpace::goal() const {
  Goal goal;
  goal.point.assign(dimension(), 0.0);
  mra_continuous_goal raw{sizeof(mra_continuous_goal), 0, goal.point.data(), 0.0};
  const mra_status status = ext_.get_goal(domain_.raw(), &raw);
  if (status != MRA_OK) fail("get_goal", status);
  if (raw.kind != MRA_CONTINUOUS_GOAL_STATE && raw.kind != MRA_CONTINUOUS_GOAL_REGION)
    bad_value("get_goal", "unknown goal kind " + std::to_string(raw.kind));
  for (uint32_t i = 0; i < dimension(); ++i)
    if (!std::isfinite(goal.point[i]) || goal.point[i] < lower_[i] || goal.point[i] > upper_[i])
      bad_value("get_goal",
                "the goal point " + point_text(goal.point.data()) + " is outside the bounds");
  if (raw.kind == MRA_CONTINUOUS_GOAL_REGION &&
      (!std::isfinite(raw.tolerance) || raw.tolerance < 0))
    bad_value("get_goal", "tolerance " + number_text(raw.tolerance) + " is not finite and >= 0");
  goal.kind = raw.kind;
  goal.tolerance = raw.kind == MRA_CONTINUOUS_GOAL_REGION ? raw.tolerance : 0.0;
  return goal;
}

double ContinuousSpace::goal_distance(const double* point) const {
  double distance = -1;
  const mra_status status = ext_.goal_distance(domain_.raw(), point, &distance);
  if (status != MRA_OK) fail("goal_distance", status);
  if (!std::isfinite(distance) || distance < 0)
    bad_value("goal_distance", "the distance of " + point_text(point) + " is " +
                                   number_text(distance) + ", not finite and >= 0");
  return distance;
}

bool ContinuousSpace::sample_goal(uint64_t draw, double* point) const {
  const mra_status status = ext_.sample_goal(domain_.raw(), draw, point);
  if (status == MRA_ERROR_NOT_FOUND) return false;
  if (status != MRA_OK) fail("sample_goal", status);
  for (uint32_t i = 0; i < dimension(); ++i)
    if (!std::isfinite(point[i]) || point[i] < lower_[i] || point[i] > upper_[i])
      bad_value("sample_goal", "the point " + point_text(point) + " is outside the bounds");
  return true;
}

bool ContinuousSpace::satisfies(const Goal& goal, const double* point) const {
  if (goal.kind == MRA_CONTINUOUS_GOAL_REGION) return goal_distance(point) <= goal.tolerance;
  for (uint32_t i = 0; i < dimension(); ++i)
    if (std::fabs(point[i] - goal.point[i]) > 1e-9 * std::max(1.0, std::fabs(goal.point[i])))
      return false;
  return true;
}

std::string ContinuousSpace::point_text(const double* point) const {
  std::string text = "(";
  for (uint32_t i = 0; i < dimension(); ++i) text += (i ? ", " : "") + number_text(point[i]);
  return text + ")";
}

// ---- GridOccupancy --------------------------------------------------------------------------

std::unique_ptr<GridOccupancy> GridOccupancy::find(const AbiDomain& domain) {
  const mra_domain* raw = domain.raw();
  if (!raw->get_extension) return nullptr;
  auto* ext = static_cast<const mra_grid_occupancy_extension*>(
      raw->get_extension(raw, MRA_EXTENSION_GRID_OCCUPANCY));
  if (!ext) return nullptr;
  const std::string prefix = domain.name() + ": " + MRA_EXTENSION_GRID_OCCUPANCY + ": ";
  // Every pointer is read only once struct_size is known to cover it.
  if (!covers(ext->struct_size, offsetof(mra_grid_occupancy_extension, state_to_cell),
              sizeof(ext->state_to_cell)) ||
      !ext->get_info || !ext->read_row || !ext->state_to_cell)
    throw PluginError(prefix + "a function is missing (struct_size " +
                      std::to_string(ext->struct_size) + ")");
  std::unique_ptr<GridOccupancy> grid(new GridOccupancy(domain, *ext));
  mra_grid_occupancy_info info{sizeof(info), 0, 0};
  const mra_status status = ext->get_info(raw, &info);
  if (status != MRA_OK) grid->fail("get_info", status);
  if (info.width < 1 || info.height < 1)
    throw PluginError(prefix + "get_info: a " + std::to_string(info.width) + "x" +
                      std::to_string(info.height) + " grid");
  grid->width_ = info.width;
  grid->height_ = info.height;
  return grid;
}

void GridOccupancy::fail(const char* call, mra_status status) const {
  const std::string what = extension_failure(domain_, MRA_EXTENSION_GRID_OCCUPANCY, call, status);
  if (status == MRA_ERROR_OUT_OF_MEMORY) throw PluginOutOfMemory(what);
  throw PluginError(what);
}

void GridOccupancy::read_row(uint32_t y, uint32_t x0, uint32_t count, uint8_t* free_cells) const {
  const mra_status status = ext_.read_row(domain_.raw(), y, x0, count, free_cells);
  if (status != MRA_OK) fail("read_row", status);
  for (uint32_t i = 0; i < count; ++i)
    if (free_cells[i] > 1)
      throw PluginError(domain_.name() + ": " + MRA_EXTENSION_GRID_OCCUPANCY + " read_row: cell (" +
                        std::to_string(x0 + i) + ", " + std::to_string(y) + ") is " +
                        std::to_string(free_cells[i]) + ", not 0 or 1");
}

void GridOccupancy::state_to_cell(const int32_t* state, uint32_t* x, uint32_t* y) const {
  const mra_status status = ext_.state_to_cell(domain_.raw(), state, x, y);
  if (status != MRA_OK) fail("state_to_cell", status);
  if (*x >= width_ || *y >= height_)
    throw PluginError(domain_.name() + ": " + MRA_EXTENSION_GRID_OCCUPANCY +
                      " state_to_cell: state " + domain_.state_to_text(state) + " gave cell (" +
                      std::to_string(*x) + ", " + std::to_string(*y) + "), outside the grid");
}

// ---- Projection -----------------------------------------------------------------------------

std::unique_ptr<Projection> Projection::find(const AbiDomain& domain) {
  const mra_domain* raw = domain.raw();
  if (!raw->get_extension) return nullptr;
  auto* ext = static_cast<const mra_projection_extension*>(
      raw->get_extension(raw, MRA_EXTENSION_PROJECTION));
  if (!ext) return nullptr;
  std::unique_ptr<Projection> p(new Projection(domain, *ext));
  // The pointers are read only once struct_size is known to cover them all.
  if (!covers(ext->struct_size, offsetof(mra_projection_extension, goal_projection),
              sizeof(ext->goal_projection)) ||
      !ext->get_info || !ext->project || !ext->lift || !ext->expand_low || !ext->low_heuristic ||
      !ext->low_distance || !ext->goal_projection)
    p->bad("get_extension",
           "a function is missing (struct_size " + std::to_string(ext->struct_size) + ")");
  mra_projection_info info{sizeof(info), 0, 0, 0};
  p->check(ext->get_info(raw, &info), "get_info");
  if (info.low_words < 1 || info.low_words > domain.state_words())
    p->bad("get_info", "low_words " + std::to_string(info.low_words) + " is not in 1.." +
                           std::to_string(domain.state_words()));
  if (info.max_low_successors < 1 || info.max_low_successors > 1u << 20 || info.max_lifted < 1 ||
      info.max_lifted > 1u << 20)
    p->bad("get_info", "max_low_successors " + std::to_string(info.max_low_successors) +
                           " or max_lifted " + std::to_string(info.max_lifted) +
                           " is not in 1..2^20");
  p->info_ = info;
  return p;
}

void Projection::check(mra_status status, const char* call) const {
  if (status == MRA_OK) return;
  const std::string what = extension_failure(domain_, MRA_EXTENSION_PROJECTION, call, status);
  if (status == MRA_ERROR_OUT_OF_MEMORY) throw PluginOutOfMemory(what);
  throw PluginError(what);
}

void Projection::bad(const char* call, const std::string& what) const {
  throw PluginError(domain_.name() + ": " + MRA_EXTENSION_PROJECTION + " " + call + ": " + what);
}

void Projection::project(const int32_t* state, int32_t* low) const {
  check(ext_.project(domain_.raw(), state, low), "project");
}

uint32_t Projection::lift(const int32_t* low, int32_t* states, int32_t* scratch) const {
  uint32_t count = 0;
  check(ext_.lift(domain_.raw(), low, info_.max_lifted, states, &count), "lift");
  if (count > info_.max_lifted) bad("lift", "count " + std::to_string(count) + " past capacity");
  const uint32_t words = domain_.state_words();
  for (uint32_t i = 0; i < count; ++i) {
    const int32_t* state = states + size_t(i) * words;
    project(state, scratch);
    if (!std::equal(scratch, scratch + info_.low_words, low))
      bad("lift", "state " + domain_.state_to_text(state) +
                      " does not project back onto the low state it was lifted from");
  }
  return count;
}

uint32_t Projection::expand_low(const int32_t* low, int32_t* states, double* costs) const {
  uint32_t count = 0;
  check(ext_.expand_low(domain_.raw(), low, info_.max_low_successors, states, costs, &count),
        "expand_low");
  if (count > info_.max_low_successors)
    bad("expand_low", "count " + std::to_string(count) + " past capacity");
  for (uint32_t i = 0; i < count; ++i)
    if (!std::isfinite(costs[i]) || !(costs[i] > 0))
      bad("expand_low", "a cost that is not finite and > 0");
  return count;
}

double Projection::low_heuristic(const int32_t* low) const {
  double h = -1;
  check(ext_.low_heuristic(domain_.raw(), low, &h), "low_heuristic");
  if (!std::isfinite(h) || h < 0) bad("low_heuristic", "a value that is not finite and >= 0");
  return h;
}

double Projection::low_distance(const int32_t* a, const int32_t* b) const {
  double d = -1;
  check(ext_.low_distance(domain_.raw(), a, b, &d), "low_distance");
  if (!std::isfinite(d) || d < 0) bad("low_distance", "a value that is not finite and >= 0");
  return d;
}

void Projection::goal_projection(int32_t* low) const {
  check(ext_.goal_projection(domain_.raw(), low), "goal_projection");
}

}  // namespace mra::loader
