#include <mra/loader/planner_adapter.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <exception>
#include <limits>
#include <new>

namespace mra::loader {
namespace {

void write_text(mra_message_buffer buffer, const std::string& text) {
  if (!buffer.data || buffer.capacity == 0) return;
  const size_t n = text.size() < buffer.capacity - 1 ? text.size() : buffer.capacity - 1;
  std::memcpy(buffer.data, text.data(), n);
  buffer.data[n] = '\0';
}

void write_error(mra_error* error, const std::string& text, const mra_config_node* node) {
  if (!error) return;
  write_text(error->message, text);
  if (error->struct_size >= offsetof(mra_error, node) + sizeof(error->node)) error->node = node;
}

// Runs `body` for an adapter's C function: MRA_OK, or the status its exception means with the
// message kept in `error` for last_error. Nothing unwinds into the caller.
template <class Body>
mra_status status_of(std::string& error, Body&& body) noexcept {
  try {
    body();
    return MRA_OK;
  } catch (const PluginOutOfMemory& ex) {
    error = ex.what();
    return MRA_ERROR_OUT_OF_MEMORY;
  } catch (const std::bad_alloc&) {
    error = "out of memory";
    return MRA_ERROR_OUT_OF_MEMORY;
  } catch (const std::exception& ex) {
    error = ex.what();
    return MRA_ERROR_INTERNAL;
  } catch (...) {
    error = "unknown exception";
    return MRA_ERROR_INTERNAL;
  }
}

// The most states or points one path may hold: a bound on what a planner can make the host copy.
constexpr uint64_t kMaxPathValues = uint64_t(1) << 28;

}  // namespace

// ---- DomainAdapter -----------------------------------------------------------------------------

DomainAdapter::DomainAdapter(const AbiDomain& domain) : domain_(domain) {
  resolution_names_ = domain.resolution_names();
  heuristic_names_ = domain.heuristic_names();
  for (const std::string& n : resolution_names_) resolution_pointers_.push_back(n.c_str());
  for (const std::string& n : heuristic_names_) heuristic_pointers_.push_back(n.c_str());
  vtable_ = {sizeof(mra_domain), this,           &get_info,   &load_problems,
             &problem_get,       &set_problem,   &expand,     &evaluate,
             &state_to_text,     &get_extension, &last_error, &destroy};
  dense_index_ = {sizeof(mra_dense_index_extension), &get_box};
  lazy_edges_ = {sizeof(mra_lazy_edges_extension), &lazy_is_lazy, &lazy_edge_valid};
}

template <class Body>
mra_status DomainAdapter::guarded(const mra_domain* d, Body&& body) noexcept {
  DomainAdapter& a = self(d);
  return status_of(a.error_, [&] { body(a); });
}

mra_status DomainAdapter::get_info(const mra_domain* d, mra_domain_info* info) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!info || info->struct_size < sizeof(mra_domain_info))
      throw PluginError("get_info: info is NULL or too small");
    info->state_words = a.domain_.state_words();
    info->resolution_count = a.domain_.resolution_count();
    info->max_successors = a.domain_.max_successors();
    info->resolution_names = a.resolution_pointers_.data();
    info->heuristic_count = a.domain_.heuristic_count();
    info->heuristic_names = a.heuristic_pointers_.data();
  });
}

mra_status DomainAdapter::load_problems(const mra_domain* d, const mra_config*, uint32_t*) {
  self(d).error_ = "load_problems: a planner does not load problems (the host owns them)";
  return MRA_ERROR_UNSUPPORTED;
}

mra_status DomainAdapter::problem_get(const mra_domain* d, uint32_t, mra_problem*) {
  self(d).error_ = "problem_get: a planner does not read problems (the host owns them)";
  return MRA_ERROR_UNSUPPORTED;
}

mra_status DomainAdapter::set_problem(const mra_domain* d, uint32_t) {
  self(d).error_ = "set_problem: a planner does not choose problems (the host owns them)";
  return MRA_ERROR_UNSUPPORTED;
}

mra_status DomainAdapter::expand(const mra_domain* d, const int32_t* state, uint32_t resolution,
                                 mra_successor_batch* out) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!state || !out) throw PluginError("expand: state and out must not be NULL");
    a.domain_.expand(state, resolution, *out);
  });
}

mra_status DomainAdapter::evaluate(const mra_domain* d, const int32_t* states, uint32_t count,
                                   double* heuristics, uint32_t* space_masks, uint32_t* flags) {
  return guarded(d, [&](DomainAdapter& a) {
    if (count > 0 && (!states || !heuristics || !space_masks || !flags))
      throw PluginError("evaluate: NULL argument");
    const size_t words = a.domain_.state_words(), hc = a.domain_.heuristic_count();
    for (uint32_t i = 0; i < count; ++i)
      a.domain_.evaluate(states + i * words, heuristics + i * hc, space_masks + i, flags + i);
  });
}

mra_status DomainAdapter::state_to_text(const mra_domain* d, const int32_t* state,
                                        mra_message_buffer text) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!state) throw PluginError("state_to_text: state is NULL");
    write_text(text, a.domain_.state_to_text(state));
  });
}

const void* DomainAdapter::get_extension(const mra_domain* d, const char* id) {
  if (!id) return nullptr;
  DomainAdapter& a = self(d);
  if (std::strcmp(id, MRA_EXTENSION_DENSE_INDEX) == 0) {
    std::vector<int32_t> lower(a.domain_.state_words());
    std::vector<uint32_t> extent(a.domain_.state_words());
    try {
      if (!a.domain_.dense_box(lower.data(), extent.data())) return nullptr;
    } catch (const std::exception&) {
      return &a.dense_index_;  // the failure is reported when get_box is called
    }
    return &a.dense_index_;
  }
  if (std::strcmp(id, MRA_EXTENSION_LAZY_EDGES_DRAFT) == 0)
    return a.domain_.offers_lazy_edges() ? &a.lazy_edges_ : nullptr;
  // The tables are filled here, on first use, so that a planner that never asks pays nothing.
  try {
    if (std::strcmp(id, MRA_EXTENSION_CONTINUOUS_SPACE) == 0) {
      if (!look_up(a.space_, a.domain_)) {
        a.error_ = domain_id_text(a.domain_) + " does not provide " + id;
        return nullptr;
      }
      a.space_table_ = {sizeof(mra_continuous_space_extension),
                        &cs_get_info,
                        &cs_state_to_point,
                        &cs_point_valid,
                        &cs_motion_valid,
                        &cs_motion_cost,
                        &cs_get_goal,
                        &cs_goal_distance,
                        &cs_sample_goal};
      return &a.space_table_;
    }
    if (std::strcmp(id, MRA_EXTENSION_GRID_OCCUPANCY) == 0) {
      if (!look_up(a.grid_, a.domain_)) {
        a.error_ = domain_id_text(a.domain_) + " does not provide " + id;
        return nullptr;
      }
      a.grid_table_ = {sizeof(mra_grid_occupancy_extension), &grid_get_info, &grid_read_row,
                       &grid_state_to_cell};
      return &a.grid_table_;
    }
    if (std::strcmp(id, MRA_EXTENSION_PROJECTION) == 0) {
      if (!look_up(a.projection_, a.domain_)) {
        a.error_ = domain_id_text(a.domain_) + " does not provide " + id;
        return nullptr;
      }
      a.projection_table_ = {sizeof(mra_projection_extension),
                             &proj_get_info,
                             &proj_project,
                             &proj_lift,
                             &proj_expand_low,
                             &proj_low_heuristic,
                             &proj_low_distance,
                             &proj_goal_projection};
      return &a.projection_table_;
    }
  } catch (const std::exception& ex) {
    // Out of memory filling a table: the planner sees the extension as absent, and why.
    a.error_ = ex.what();
  }
  return nullptr;
}

template <class Reader>
bool DomainAdapter::look_up(Offered<Reader>& offered, const AbiDomain& domain) {
  if (!offered.looked) {
    offered.looked = true;
    try {
      offered.reader = Reader::find(domain);
      if (!offered.reader) return false;
    } catch (const PluginError& ex) {
      // A malformed extension is offered, and every call through it fails with the reason, so
      // the planner reports it (with the domain's name) as it reports any failed call.
      offered.broken = ex.what();
    }
  }
  return offered.reader || !offered.broken.empty();
}

template <class Reader>
const Reader& DomainAdapter::reader_of(const Offered<Reader>& offered) {
  if (!offered.reader) throw PluginError(offered.broken);
  return *offered.reader;
}

mra_status DomainAdapter::lazy_is_lazy(const mra_domain* d, uint32_t* lazy) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!lazy) throw PluginError("is_lazy: NULL argument");
    *lazy = a.domain_.lazy_edges() ? 1u : 0u;
  });
}

mra_status DomainAdapter::lazy_edge_valid(const mra_domain* d, const int32_t* from,
                                          const int32_t* to, uint32_t* valid) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!from || !to || !valid) throw PluginError("edge_valid: NULL argument");
    *valid = a.domain_.edge_valid(from, to) ? 1u : 0u;
  });
}

mra_status DomainAdapter::get_box(const mra_domain* d, int32_t* lower, uint32_t* extent) {
  mra_status status = MRA_OK;
  const mra_status guard = guarded(d, [&](DomainAdapter& a) {
    if (!lower || !extent) throw PluginError("get_box: NULL argument");
    if (!a.domain_.dense_box(lower, extent)) {
      a.error_ = "no dense box for this problem";
      status = MRA_ERROR_UNSUPPORTED;
    }
  });
  return guard != MRA_OK ? guard : status;
}

// ---- mra.continuous_space/1 ---------------------------------------------------------------------

mra_status DomainAdapter::cs_get_info(const mra_domain* d, mra_continuous_info* info) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!info || info->struct_size < sizeof(mra_continuous_info))
      throw PluginError("continuous_space get_info: info is NULL or too small");
    const ContinuousSpace& cs = reader_of(a.space_);
    info->dimension = cs.dimension();
    info->lower = cs.lower().data();
    info->upper = cs.upper().data();
    info->wraps = cs.wraps().data();
    info->motion_resolution = cs.motion_resolution();
  });
}

mra_status DomainAdapter::cs_state_to_point(const mra_domain* d, const int32_t* state,
                                            double* point) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!state || !point) throw PluginError("continuous_space state_to_point: NULL argument");
    reader_of(a.space_).point_of(state, point);
  });
}

mra_status DomainAdapter::cs_point_valid(const mra_domain* d, const double* point, int32_t* valid) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!point || !valid) throw PluginError("continuous_space point_valid: NULL argument");
    *valid = reader_of(a.space_).valid(point) ? 1 : 0;
  });
}

mra_status DomainAdapter::cs_motion_valid(const mra_domain* d, const double* from, const double* to,
                                          int32_t* valid) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!from || !to || !valid) throw PluginError("continuous_space motion_valid: NULL argument");
    *valid = reader_of(a.space_).motion_valid(from, to) ? 1 : 0;
  });
}

mra_status DomainAdapter::cs_motion_cost(const mra_domain* d, const double* from, const double* to,
                                         double* cost) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!from || !to || !cost) throw PluginError("continuous_space motion_cost: NULL argument");
    *cost = reader_of(a.space_).motion_cost(from, to);
  });
}

mra_status DomainAdapter::cs_get_goal(const mra_domain* d, mra_continuous_goal* goal) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!goal || goal->struct_size < sizeof(mra_continuous_goal) || !goal->point)
      throw PluginError("continuous_space get_goal: goal is NULL, too small or has no point");
    const ContinuousSpace::Goal g = reader_of(a.space_).goal();
    std::copy(g.point.begin(), g.point.end(), goal->point);
    goal->kind = g.kind;
    goal->tolerance = g.tolerance;
  });
}

mra_status DomainAdapter::cs_goal_distance(const mra_domain* d, const double* point,
                                           double* distance) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!point || !distance) throw PluginError("continuous_space goal_distance: NULL argument");
    *distance = reader_of(a.space_).goal_distance(point);
  });
}

mra_status DomainAdapter::cs_sample_goal(const mra_domain* d, uint64_t draw, double* point) {
  bool found = true;
  const mra_status status = guarded(d, [&](DomainAdapter& a) {
    if (!point) throw PluginError("continuous_space sample_goal: point is NULL");
    found = reader_of(a.space_).sample_goal(draw, point);
    if (!found) a.error_ = "sample_goal: draw " + std::to_string(draw) + " gave no goal point";
  });
  return status == MRA_OK && !found ? MRA_ERROR_NOT_FOUND : status;
}

// ---- mra.grid_occupancy/1 -----------------------------------------------------------------------

mra_status DomainAdapter::grid_get_info(const mra_domain* d, mra_grid_occupancy_info* info) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!info || info->struct_size < sizeof(mra_grid_occupancy_info))
      throw PluginError("grid_occupancy get_info: info is NULL or too small");
    const GridOccupancy& grid = reader_of(a.grid_);
    info->width = grid.width();
    info->height = grid.height();
  });
}

mra_status DomainAdapter::grid_read_row(const mra_domain* d, uint32_t y, uint32_t x0,
                                        uint32_t count, uint8_t* free_cells) {
  bool outside = false;
  const mra_status status = guarded(d, [&](DomainAdapter& a) {
    const GridOccupancy& grid = reader_of(a.grid_);
    if (count > 0 && !free_cells) throw PluginError("grid_occupancy read_row: free_cells is NULL");
    // Checked here, so a planner's bad request is its own error, not the domain's.
    if (y >= grid.height() || x0 > grid.width() || count > grid.width() - x0) {
      outside = true;
      a.error_ = "grid_occupancy read_row: cells (" + std::to_string(x0) + ".." +
                 std::to_string(uint64_t(x0) + count) + ", " + std::to_string(y) + ") leave the " +
                 std::to_string(grid.width()) + "x" + std::to_string(grid.height()) + " grid";
      return;
    }
    grid.read_row(y, x0, count, free_cells);
  });
  return status == MRA_OK && outside ? MRA_ERROR_INVALID_ARGUMENT : status;
}

mra_status DomainAdapter::grid_state_to_cell(const mra_domain* d, const int32_t* state, uint32_t* x,
                                             uint32_t* y) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!state || !x || !y) throw PluginError("grid_occupancy state_to_cell: NULL argument");
    reader_of(a.grid_).state_to_cell(state, x, y);
  });
}

// ---- mra.projection/1 ---------------------------------------------------------------------------

mra_status DomainAdapter::proj_get_info(const mra_domain* d, mra_projection_info* info) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!info || info->struct_size < sizeof(mra_projection_info))
      throw PluginError("projection get_info: info is NULL or too small");
    const Projection& p = reader_of(a.projection_);
    info->low_words = p.low_words();
    info->max_low_successors = p.max_low_successors();
    info->max_lifted = p.max_lifted();
  });
}

mra_status DomainAdapter::proj_project(const mra_domain* d, const int32_t* state, int32_t* low) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!state || !low) throw PluginError("projection project: NULL argument");
    reader_of(a.projection_).project(state, low);
  });
}

mra_status DomainAdapter::proj_lift(const mra_domain* d, const int32_t* low, uint32_t capacity,
                                    int32_t* states, uint32_t* count) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!low || !count || (capacity > 0 && !states))
      throw PluginError("projection lift: NULL argument");
    const Projection& p = reader_of(a.projection_);
    const size_t words = a.domain_.state_words();
    a.lift_check_.resize(p.low_words());
    if (capacity >= p.max_lifted()) {
      *count = p.lift(low, states, a.lift_check_.data());
      return;
    }
    a.lifted_.resize(size_t(p.max_lifted()) * words);
    const uint32_t n = std::min(p.lift(low, a.lifted_.data(), a.lift_check_.data()), capacity);
    std::copy(a.lifted_.begin(), a.lifted_.begin() + ptrdiff_t(n * words), states);
    *count = n;
  });
}

mra_status DomainAdapter::proj_expand_low(const mra_domain* d, const int32_t* low,
                                          uint32_t capacity, int32_t* states, double* costs,
                                          uint32_t* count) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!low || !count || (capacity > 0 && (!states || !costs)))
      throw PluginError("projection expand_low: NULL argument");
    const Projection& p = reader_of(a.projection_);
    if (capacity >= p.max_low_successors()) {
      *count = p.expand_low(low, states, costs);
      return;
    }
    a.low_states_.resize(size_t(p.max_low_successors()) * p.low_words());
    a.low_costs_.resize(p.max_low_successors());
    const uint32_t n =
        std::min(p.expand_low(low, a.low_states_.data(), a.low_costs_.data()), capacity);
    std::copy(a.low_states_.begin(), a.low_states_.begin() + ptrdiff_t(size_t(n) * p.low_words()),
              states);
    std::copy(a.low_costs_.begin(), a.low_costs_.begin() + n, costs);
    *count = n;
  });
}

mra_status DomainAdapter::proj_low_heuristic(const mra_domain* d, const int32_t* low, double* h) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!low || !h) throw PluginError("projection low_heuristic: NULL argument");
    *h = reader_of(a.projection_).low_heuristic(low);
  });
}

mra_status DomainAdapter::proj_low_distance(const mra_domain* d, const int32_t* x, const int32_t* y,
                                            double* distance) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!x || !y || !distance) throw PluginError("projection low_distance: NULL argument");
    *distance = reader_of(a.projection_).low_distance(x, y);
  });
}

mra_status DomainAdapter::proj_goal_projection(const mra_domain* d, int32_t* low) {
  return guarded(d, [&](DomainAdapter& a) {
    if (!low) throw PluginError("projection goal_projection: low is NULL");
    reader_of(a.projection_).goal_projection(low);
  });
}

void DomainAdapter::last_error(const mra_domain* d, mra_error* error) {
  write_error(error, self(d).error_, nullptr);
}

// ---- AbiPlanner --------------------------------------------------------------------------------

namespace {

// The host's side of mra_planner_output: what a solve writes, checked as it is written.
struct OutputSink {
  mra_planner_output out{};
  PlannerRun* run = nullptr;
  uint32_t state_words = 0, dimension = 0, path_kind = 0, queue_count = 0;
  std::string refusal;  // the first refused call, reported as the solve's error

  static OutputSink& of(mra_planner_output* self) {
    return *static_cast<OutputSink*>(self->host_data);
  }
  mra_status refuse(const std::string& why) {
    if (refusal.empty()) refusal = why;
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  static bool valid_cost(double cost) { return std::isfinite(cost) && cost >= 0; }

  static mra_status set_path(mra_planner_output* self, const int32_t* states, uint32_t count,
                             double cost) noexcept {
    OutputSink& s = of(self);
    if (s.path_kind != MRA_PATH_STATES)
      return s.refuse("set_path: the planner's info says its paths are points");
    if (!states || count == 0) return s.refuse("set_path: an empty path");
    if (uint64_t(count) * s.state_words > kMaxPathValues)
      return s.refuse("set_path: " + std::to_string(count) + " states is too long a path");
    if (!valid_cost(cost)) return s.refuse("set_path: the cost is not finite and >= 0");
    try {
      s.run->path.assign(states, states + size_t(count) * s.state_words);
    } catch (const std::bad_alloc&) {
      return MRA_ERROR_OUT_OF_MEMORY;
    }
    s.run->path_count = count;
    s.run->cost = cost;
    return MRA_OK;
  }
  static mra_status set_points(mra_planner_output* self, const double* points, uint32_t count,
                               double cost) noexcept {
    OutputSink& s = of(self);
    if (s.path_kind != MRA_PATH_POINTS)
      return s.refuse("set_points: the planner's info says its paths are states");
    if (s.dimension == 0) return s.refuse("set_points: the domain has no continuous space");
    if (!points || count == 0) return s.refuse("set_points: an empty path");
    if (uint64_t(count) * s.dimension > kMaxPathValues)
      return s.refuse("set_points: " + std::to_string(count) + " points is too long a path");
    if (!valid_cost(cost)) return s.refuse("set_points: the cost is not finite and >= 0");
    for (size_t i = 0; i < size_t(count) * s.dimension; ++i)
      if (!std::isfinite(points[i])) return s.refuse("set_points: a coordinate is not finite");
    try {
      s.run->points.assign(points, points + size_t(count) * s.dimension);
    } catch (const std::bad_alloc&) {
      return MRA_ERROR_OUT_OF_MEMORY;
    }
    s.run->path_count = count;
    s.run->cost = cost;
    return MRA_OK;
  }
  static mra_status set_expansions(mra_planner_output* self, uint64_t total,
                                   const uint64_t* per_queue, const char* const* names,
                                   uint32_t count) noexcept {
    OutputSink& s = of(self);
    if (count != 0 && count != s.queue_count)
      return s.refuse("set_expansions: " + std::to_string(count) + " queues, but get_info said " +
                      std::to_string(s.queue_count));
    if (count != 0 && (!per_queue || !names)) return s.refuse("set_expansions: NULL arrays");
    uint64_t sum = 0;
    try {
      s.run->expansions.assign(per_queue, per_queue + count);
      s.run->queue_names.clear();
      for (uint32_t i = 0; i < count; ++i) {
        if (!names[i])
          return s.refuse("set_expansions: queue " + std::to_string(i) + " has no name");
        s.run->queue_names.emplace_back(names[i], strnlen(names[i], 64));
        sum += per_queue[i];
      }
    } catch (const std::bad_alloc&) {
      return MRA_ERROR_OUT_OF_MEMORY;
    }
    if (count != 0 && sum != total)
      return s.refuse("set_expansions: the queues' expansions sum to " + std::to_string(sum) +
                      ", not the total " + std::to_string(total));
    s.run->total_expansions = total;
    return MRA_OK;
  }
  static mra_status add_stat(mra_planner_output* self, const char* name, double value) noexcept {
    OutputSink& s = of(self);
    if (!name) return s.refuse("add_stat: the name is NULL");
    const size_t n = strnlen(name, 49);
    bool ok = n > 0 && n <= 48;
    for (size_t i = 0; ok && i < n; ++i)
      ok = (name[i] >= 'a' && name[i] <= 'z') || (name[i] >= '0' && name[i] <= '9') ||
           name[i] == '_';
    if (!ok) return s.refuse("add_stat: a name must be 1 to 48 of [a-z0-9_]");
    if (!std::isfinite(value)) return s.refuse(std::string("add_stat: ") + name + " is not finite");
    if (s.run->stats.size() >= 256) return s.refuse("add_stat: more than 256 statistics");
    try {
      for (auto& stat : s.run->stats)
        if (stat.first == name) return stat.second = value, MRA_OK;
      s.run->stats.emplace_back(name, value);
    } catch (const std::bad_alloc&) {
      return MRA_ERROR_OUT_OF_MEMORY;
    }
    return MRA_OK;
  }
  static mra_status add_solution(mra_planner_output* self, double seconds, double cost,
                                 uint64_t expansions) noexcept {
    return of(self).solution("add_solution", seconds, cost,
                             std::numeric_limits<double>::quiet_NaN(), expansions);
  }
  static mra_status add_solution_bounded(mra_planner_output* self, double seconds, double cost,
                                         double bound, uint64_t expansions) noexcept {
    OutputSink& s = of(self);
    if (!(bound >= 1.0))  // NaN fails too; +inf (no bound) passes
      return s.refuse("add_solution_bounded: the bound is not >= 1 (+inf for none)");
    return s.solution("add_solution_bounded", seconds, cost, bound, expansions);
  }
  mra_status solution(const char* call, double seconds, double cost, double bound,
                      uint64_t expansions) noexcept {
    const std::string at = std::string(call) + ": ";
    if (!std::isfinite(seconds) || seconds < 0)
      return refuse(at + "the time is not finite and >= 0");
    if (!valid_cost(cost)) return refuse(at + "the cost is not finite and >= 0");
    if (!run->solutions.empty() && cost > run->solutions.back().cost)
      return refuse(at + "the cost rose from " + std::to_string(run->solutions.back().cost) +
                    " to " + std::to_string(cost));
    if (!run->solutions.empty() && seconds < run->solutions.back().seconds)
      return refuse(at + "the time fell from " + std::to_string(run->solutions.back().seconds) +
                    " to " + std::to_string(seconds));
    if (run->solutions.size() >= 100000) return refuse(at + "too many solutions");
    try {
      run->solutions.push_back({seconds, cost, bound, expansions});
    } catch (const std::bad_alloc&) {
      return MRA_ERROR_OUT_OF_MEMORY;
    }
    return MRA_OK;
  }
  static mra_status record_expansion(mra_planner_output* self, const int32_t* state,
                                     uint32_t queue) noexcept {
    OutputSink& s = of(self);
    if (!s.out.record_expansions) return MRA_OK;  // not asked for: ignored
    if (!state) return s.refuse("record_expansion: the state is NULL");
    if (s.queue_count != 0 && queue >= s.queue_count)
      return s.refuse("record_expansion: queue " + std::to_string(queue) + " of " +
                      std::to_string(s.queue_count));
    try {
      s.run->expanded_states.insert(s.run->expanded_states.end(), state, state + s.state_words);
      s.run->expanded_queues.push_back(queue);
    } catch (const std::bad_alloc&) {
      return MRA_ERROR_OUT_OF_MEMORY;
    }
    return MRA_OK;
  }
};

const char* outcome_name(uint32_t outcome) {
  switch (outcome) {
    case MRA_SOLVE_SOLVED: return "solved";
    case MRA_SOLVE_NO_PATH: return "no_path";
    case MRA_SOLVE_TIMEOUT: return "timeout";
    case MRA_SOLVE_EXPANSION_LIMIT: return "expansion_limit";
    case MRA_SOLVE_STOPPED: return "stopped";
  }
  return nullptr;
}

}  // namespace

AbiPlanner::AbiPlanner(const Plugin& plugin, const ConfigTree& config, const AbiDomain& domain,
                       const HostServices& host, const std::string& label)
    : plugin_(plugin), label_(label), adapter_(domain), domain_(domain) {
  const mra_planner_factory& factory = plugin.planner_factory();
  const mra_config view = config.view();
  char message[2048];
  message[0] = '\0';
  mra_error error{sizeof(mra_error), {message, sizeof message}, nullptr};
  mra_planner* created = nullptr;
  const mra_status status =
      factory.create(&factory, host.instance("planner '" + label + "'"), plugin.id().c_str(), &view,
                     adapter_.raw(), &created, &error);
  if (status != MRA_OK || !created) {
    // The plugin's own words: the caller names the planner.
    const mra_config_node* node = config.owns(error.node) ? error.node : nullptr;
    throw PluginError(message[0] ? std::string(message)
                                 : "create: " + std::string(status == MRA_OK ? "returned no planner"
                                                                             : status_name(status)),
                      node);
  }
  planner_ = created;
  if (planner_->struct_size < sizeof(mra_planner) || !planner_->get_info || !planner_->solve ||
      !planner_->last_error || !planner_->destroy) {
    // Without a destroy it can only leak; with one, release what it made.
    if (planner_->struct_size >= offsetof(mra_planner, destroy) + sizeof(planner_->destroy) &&
        planner_->destroy)
      planner_->destroy(planner_);
    planner_ = nullptr;
    throw PluginError(name() +
                      ": create returned a vtable that is too small or has a NULL function");
  }
  info_.struct_size = sizeof info_;
  const mra_status info_status = planner_->get_info(planner_, &info_);
  if (info_status != MRA_OK) fail("get_info", info_status);
  if (info_.path_kind != MRA_PATH_STATES && info_.path_kind != MRA_PATH_POINTS)
    throw PluginError(name() + ": get_info: path_kind " + std::to_string(info_.path_kind) +
                      " is neither MRA_PATH_STATES nor MRA_PATH_POINTS");
  const uint32_t resolutions = domain.resolution_count();
  const uint32_t allowed = resolutions >= 32 ? 0xffffffffu : (1u << resolutions) - 1;
  if (info_.path_kind == MRA_PATH_STATES &&
      (info_.path_resolutions == 0 || (info_.path_resolutions & ~allowed) != 0))
    throw PluginError(name() + ": get_info: path_resolutions " +
                      std::to_string(info_.path_resolutions) + " is not a non-empty mask of the " +
                      std::to_string(resolutions) + " resolutions");
  if (info_.queue_count > 1024)
    throw PluginError(name() + ": get_info: queue_count " + std::to_string(info_.queue_count) +
                      " is more than 1024");
}

AbiPlanner::~AbiPlanner() {
  if (planner_) planner_->destroy(planner_);
}

std::string AbiPlanner::name() const {
  return "planner '" + label_ + "' (" + plugin_.id() + " in '" + plugin_.path() + "')";
}

void AbiPlanner::fail(const char* call, mra_status status) const {
  char message[2048];
  message[0] = '\0';
  mra_error error{sizeof(mra_error), {message, sizeof message}, nullptr};
  planner_->last_error(planner_, &error);
  const std::string what =
      name() + ": " + call + ": " + (message[0] ? std::string(message) : status_name(status));
  if (status == MRA_ERROR_OUT_OF_MEMORY) throw PluginOutOfMemory(what);
  throw PluginError(what);
}

PlannerRun AbiPlanner::solve(const int32_t* start, double time_limit_seconds,
                             uint64_t max_expansions, bool record_expansions, uint32_t dimension) {
  PlannerRun run;
  OutputSink sink;
  sink.run = &run;
  sink.state_words = domain_.state_words();
  sink.dimension = dimension;
  sink.path_kind = info_.path_kind;
  sink.queue_count = info_.queue_count;
  sink.out.struct_size = sizeof(mra_planner_output);
  sink.out.host_data = &sink;
  sink.out.record_expansions = record_expansions ? 1 : 0;
  sink.out.set_path = &OutputSink::set_path;
  sink.out.set_points = &OutputSink::set_points;
  sink.out.set_expansions = &OutputSink::set_expansions;
  sink.out.add_stat = &OutputSink::add_stat;
  sink.out.add_solution = &OutputSink::add_solution;
  sink.out.record_expansion = &OutputSink::record_expansion;
  sink.out.add_solution_bounded = &OutputSink::add_solution_bounded;
  const mra_termination termination{sizeof(mra_termination), 0, time_limit_seconds, max_expansions};
  const mra_status status = planner_->solve(planner_, start, &termination, &sink.out);
  if (status != MRA_OK) fail("solve", status);
  if (!sink.refusal.empty()) throw PluginError(name() + ": " + sink.refusal);
  const mra_planner_output& out = sink.out;
  if (!outcome_name(out.outcome))
    throw PluginError(name() + ": solve: outcome " + std::to_string(out.outcome) +
                      " is not one of MRA_SOLVE_*");
  if (out.outcome == MRA_SOLVE_SOLVED && run.path_count == 0)
    throw PluginError(name() + ": solve: solved, but no path was given");
  if (out.outcome != MRA_SOLVE_SOLVED) {
    run.path.clear();
    run.points.clear();
    run.path_count = 0;
    run.cost = -1.0;
  }
  for (double seconds : {out.setup_seconds, out.search_seconds, out.post_seconds})
    if (!std::isfinite(seconds) || seconds < 0)
      throw PluginError(name() + ": solve: a time is not finite and >= 0");
  run.outcome = out.outcome;
  run.generated = out.generated;
  run.memory_bytes = out.memory_bytes;
  run.iterations = out.iterations == 0 ? 1 : out.iterations;
  run.setup_seconds = out.setup_seconds;
  run.search_seconds = out.search_seconds;
  run.post_seconds = out.post_seconds;
  return run;
}

// ---- SchedulerService --------------------------------------------------------------------------

// An mra_scheduler over an AbiScheduler, whose choose is checked here before the planner sees it.
struct SchedulerService::Adapter {
  mra_scheduler vtable{};
  std::unique_ptr<AbiScheduler> scheduler;
  std::string error;

  static Adapter& of(const mra_scheduler* s) { return *static_cast<Adapter*>(s->plugin_data); }
  template <class Body>
  static mra_status guarded(const mra_scheduler* s, Body&& body) noexcept {
    Adapter& a = of(s);
    return status_of(a.error, [&] { body(a); });
  }
  static mra_status reset(const mra_scheduler* s, const mra_search_info* search) {
    return guarded(s, [&](Adapter& a) {
      if (!search) throw PluginError("reset: search is NULL");
      a.scheduler->reset(*search);
    });
  }
  static mra_status choose(const mra_scheduler* s, const mra_queue_stats* stats, uint32_t count,
                           uint32_t* chosen) {
    return guarded(s, [&](Adapter& a) {
      if (!stats || !chosen || count == 0) throw PluginError("choose: no queues");
      const uint32_t q = a.scheduler->choose(stats, count);
      const size_t stride = stats[0].struct_size;
      if (q >= count)
        throw PluginError(a.scheduler->name() + ": choose: queue " + std::to_string(q) + " of " +
                          std::to_string(count));
      const auto* chosen_stats = reinterpret_cast<const mra_queue_stats*>(
          reinterpret_cast<const char*>(stats) + q * stride);
      if (chosen_stats->size == 0)
        throw PluginError(a.scheduler->name() + ": choose: queue " + std::to_string(q) +
                          " is empty");
      *chosen = q;
    });
  }
  static mra_status feedback(const mra_scheduler* s, uint32_t queue, const mra_queue_stats* stats,
                             uint32_t count) {
    return guarded(s, [&](Adapter& a) { a.scheduler->feedback(queue, stats, count); });
  }
  static void last_error(const mra_scheduler* s, mra_error* error) {
    write_error(error, of(s).error, nullptr);
  }
  static void destroy(const mra_scheduler* s) { delete &of(s); }
};

SchedulerService::SchedulerService(HostServices& host, std::vector<std::string> plugin_dirs)
    : host_(host), dirs_(std::move(plugin_dirs)) {
  table_ = {sizeof(mra_host_schedulers), &create};
  host_.set_extension(MRA_HOST_EXTENSION_SCHEDULERS, &table_, this);
}

SchedulerService::~SchedulerService() {
  host_.set_extension(MRA_HOST_EXTENSION_SCHEDULERS, nullptr, nullptr);
}

std::vector<std::pair<std::string, const Plugin*>> SchedulerService::plugins() const {
  return used_;
}

mra_status SchedulerService::create(const mra_host* host, const char* plugin,
                                    const mra_config* config, uint64_t seed, mra_scheduler** out,
                                    mra_error* error) noexcept {
  if (out) *out = nullptr;
  auto* service = static_cast<SchedulerService*>(
      HostServices::extension_context(host, MRA_HOST_EXTENSION_SCHEDULERS));
  if (!service) return MRA_ERROR_UNSUPPORTED;
  if (!plugin || !config || !config->root || !out) {
    write_error(error, "create: plugin, config and out must not be NULL", nullptr);
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  try {
    const std::string base_dir = config->base_dir ? config->base_dir : "";
    const auto key = std::make_pair(std::string(plugin), base_dir);
    auto found = service->found_.find(key);
    if (found == service->found_.end()) {
      Plugin file;
      try {
        file = find_plugin(plugin, base_dir, service->dirs_, PluginKind::kScheduler);
      } catch (const PluginError& ex) {
        write_error(error, ex.what(), nullptr);
        return MRA_ERROR_NOT_FOUND;
      }
      found = service->found_.emplace(key, file).first;
      service->used_.emplace_back("scheduler of " + HostServices::source_of(host), &found->second);
    }
    // A view of the caller's tree: the scheduler reads it during create only.
    ConfigTree tree("", base_dir);
    tree.set_root(config->root);
    auto adapter = std::make_unique<Adapter>();
    adapter->scheduler = std::make_unique<AbiScheduler>(
        found->second, tree, service->host_, seed,
        "scheduler '" + found->second.id() + "' of " + HostServices::source_of(host));
    adapter->vtable = {sizeof(mra_scheduler),
                       adapter.get(),
                       &Adapter::reset,
                       &Adapter::choose,
                       adapter->scheduler->wants_feedback() ? &Adapter::feedback : nullptr,
                       &Adapter::last_error,
                       &Adapter::destroy};
    *out = &adapter.release()->vtable;
    return MRA_OK;
  } catch (const PluginOutOfMemory& ex) {
    write_error(error, ex.what(), nullptr);
    return MRA_ERROR_OUT_OF_MEMORY;
  } catch (const PluginError& ex) {
    write_error(error, ex.what(), ex.node());
    return MRA_ERROR_INVALID_ARGUMENT;
  } catch (const std::bad_alloc&) {
    write_error(error, "out of memory", nullptr);
    return MRA_ERROR_OUT_OF_MEMORY;
  } catch (const std::exception& ex) {
    write_error(error, ex.what(), nullptr);
    return MRA_ERROR_INTERNAL;
  }
}

}  // namespace mra::loader
