// The host's checked readers of a loaded domain's extensions: mra.continuous_space/1,
// mra.grid_occupancy/1 and mra.projection/1 as C++ objects that check every value the plugin
// returns (finite, in range, a known kind) and turn failures into PluginError naming the domain,
// the call and the plugin's own message. The host's path checks and the planner adapter
// (planner_adapter.hpp) both read the extensions through them.
#pragma once

#include <mra/abi/ext/continuous_space.h>
#include <mra/abi/ext/grid_occupancy.h>
#include <mra/abi/ext/projection.h>
#include <mra/loader/plugin_loader.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mra::loader {

class ContinuousSpace {
 public:
  // The domain's mra.continuous_space/1, or nullptr when it offers none. A malformed extension
  // (short struct, NULL function, bad bounds) throws PluginError naming the domain.
  static std::unique_ptr<ContinuousSpace> find(const AbiDomain& domain);

  uint32_t dimension() const { return uint32_t(lower_.size()); }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  const std::vector<uint8_t>& wraps() const { return wraps_; }
  bool wraps(uint32_t i) const { return wraps_[i] != 0; }
  double motion_resolution() const { return motion_resolution_; }
  const AbiDomain& domain() const { return domain_; }

  // The point lattice state `state` stands for.
  std::vector<double> point_of(const int32_t* state) const;
  // The same into `point` (dimension() values), without allocating.
  void point_of(const int32_t* state, double* point) const;
  bool valid(const double* point) const;
  bool motion_valid(const double* from, const double* to) const;
  double motion_cost(const double* from, const double* to) const;
  struct Goal {
    uint32_t kind = MRA_CONTINUOUS_GOAL_STATE;
    std::vector<double> point;
    double tolerance = 0.0;
  };
  Goal goal() const;  // of the current problem
  double goal_distance(const double* point) const;
  // False when this draw gave no goal point.
  bool sample_goal(uint64_t draw, double* point) const;
  // Whether `point` satisfies `goal` (a STATE goal within a relative 1e-9 of its point).
  bool satisfies(const Goal& goal, const double* point) const;
  // "(12.5, 40.25)": shortest text that reads back to the same doubles.
  std::string point_text(const double* point) const;

 private:
  ContinuousSpace(const AbiDomain& domain, const mra_continuous_space_extension& ext)
      : domain_(domain), ext_(ext) {}
  [[noreturn]] void fail(const char* call, mra_status status) const;
  [[noreturn]] void bad_value(const char* call, const std::string& what) const;
  const AbiDomain& domain_;
  const mra_continuous_space_extension& ext_;
  std::vector<double> lower_, upper_;
  std::vector<uint8_t> wraps_;
  double motion_resolution_ = 0.0;
};

class GridOccupancy {
 public:
  // The domain's mra.grid_occupancy/1, or nullptr when it offers none.
  static std::unique_ptr<GridOccupancy> find(const AbiDomain& domain);
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  // free_cells[i] = 1 when cell (x0 + i, y) is free, else 0; every value checked.
  void read_row(uint32_t y, uint32_t x0, uint32_t count, uint8_t* free_cells) const;
  void state_to_cell(const int32_t* state, uint32_t* x, uint32_t* y) const;

 private:
  GridOccupancy(const AbiDomain& domain, const mra_grid_occupancy_extension& ext)
      : domain_(domain), ext_(ext) {}
  [[noreturn]] void fail(const char* call, mra_status status) const;
  const AbiDomain& domain_;
  const mra_grid_occupancy_extension& ext_;
  uint32_t width_ = 0, height_ = 0;
};

class Projection {
 public:
  // The domain's mra.projection/1, or nullptr when it offers none.
  static std::unique_ptr<Projection> find(const AbiDomain& domain);
  uint32_t low_words() const { return info_.low_words; }
  uint32_t max_low_successors() const { return info_.max_low_successors; }
  uint32_t max_lifted() const { return info_.max_lifted; }

  void project(const int32_t* state, int32_t* low) const;
  // Up to max_lifted() states (state_words each) to `states`; `scratch` holds low_words()
  // values: each lifted state's projection is checked against `low`.
  uint32_t lift(const int32_t* low, int32_t* states, int32_t* scratch) const;
  // Up to max_low_successors() low states and their costs (finite, > 0).
  uint32_t expand_low(const int32_t* low, int32_t* states, double* costs) const;
  double low_heuristic(const int32_t* low) const;
  double low_distance(const int32_t* a, const int32_t* b) const;
  void goal_projection(int32_t* low) const;

 private:
  Projection(const AbiDomain& domain, const mra_projection_extension& ext)
      : domain_(domain), ext_(ext) {}
  void check(mra_status status, const char* call) const;
  [[noreturn]] void bad(const char* call, const std::string& what) const;
  const AbiDomain& domain_;
  const mra_projection_extension& ext_;
  mra_projection_info info_{};
};

// Whether a plugin struct of `struct_size` bytes wholly holds the member at `offset` of `size`
// bytes. A reader checks this before it reads the member.
inline bool covers(uint32_t struct_size, size_t offset, size_t size) {
  return struct_size >= offset + size;
}

// "<domain>: <extension> <call>: <the plugin's last_error> (<STATUS>)": a failed extension call.
std::string extension_failure(const AbiDomain& domain, const char* extension, const char* call,
                              mra_status status);

// "domain 'grid2d'": the domain as messages about a missing extension name it.
std::string domain_id_text(const AbiDomain& domain);

}  // namespace mra::loader
