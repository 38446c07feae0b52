// The host side of mra.continuous_space/1 and mra.grid_occupancy/1: the extensions of a loaded
// domain as C++ objects that check every value the plugin returns (finite, in range, a known
// kind) and turn failures into loader::PluginError with the plugin's own message. And the
// independent check of a continuous path, the counterpart of the lattice path check.
#pragma once

#include <mra/abi/ext/continuous_space.h>
#include <mra/abi/ext/grid_occupancy.h>
#include <mra/loader/plugin_loader.hpp>

#include "experiment.hpp"
#include "planners/planner.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mra::host {

class ContinuousSpace {
 public:
  // The domain's mra.continuous_space/1, or nullptr when it offers none. A malformed extension
  // (short struct, NULL function, bad bounds) throws PluginError naming the domain.
  static std::unique_ptr<ContinuousSpace> find(const loader::AbiDomain& domain);

  uint32_t dimension() const { return uint32_t(lower_.size()); }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  bool wraps(uint32_t i) const { return wraps_[i] != 0; }
  double motion_resolution() const { return motion_resolution_; }
  const loader::AbiDomain& domain() const { return domain_; }

  // The point lattice state `state` stands for.
  std::vector<double> point_of(const int32_t* state) const;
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
  ContinuousSpace(const loader::AbiDomain& domain, const mra_continuous_space_extension& ext)
      : domain_(domain), ext_(ext) {}
  [[noreturn]] void fail(const char* call, mra_status status) const;
  [[noreturn]] void bad_value(const char* call, const std::string& what) const;
  const loader::AbiDomain& domain_;
  const mra_continuous_space_extension& ext_;
  std::vector<double> lower_, upper_;
  std::vector<uint8_t> wraps_;
  double motion_resolution_ = 0.0;
};

class GridOccupancy {
 public:
  // The domain's mra.grid_occupancy/1, or nullptr when it offers none.
  static std::unique_ptr<GridOccupancy> find(const loader::AbiDomain& domain);
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  // free_cells[i] = 1 when cell (x0 + i, y) is free, else 0; every value checked.
  void read_row(uint32_t y, uint32_t x0, uint32_t count, uint8_t* free_cells) const;
  void state_to_cell(const int32_t* state, uint32_t* x, uint32_t* y) const;

 private:
  GridOccupancy(const loader::AbiDomain& domain, const mra_grid_occupancy_extension& ext)
      : domain_(domain), ext_(ext) {}
  [[noreturn]] void fail(const char* call, mra_status status) const;
  const loader::AbiDomain& domain_;
  const mra_grid_occupancy_extension& ext_;
  uint32_t width_ = 0, height_ = 0;
};

// Whether a plugin struct of `struct_size` bytes wholly holds the member at `offset` of `size`
// bytes. A reader checks this before it reads the member.
inline bool covers(uint32_t struct_size, size_t offset, size_t size) {
  return struct_size >= offset + size;
}

// "<domain>: <extension> <call>: <the plugin's last_error> (<STATUS>)": a failed extension call.
std::string extension_failure(const loader::AbiDomain& domain, const char* extension,
                              const char* call, mra_status status);

// The error of a planner kind that needs an extension the domain lacks.
std::string missing_extension(const std::string& label, const std::string& algorithm,
                              const char* extension, const loader::AbiDomain& domain);

// The checked wrapper `find(domain)` returns (a std::unique_ptr) for planner `config`: a
// malformed extension (PluginError) and a missing one are InputErrors at the planner's line.
template <class Find>
auto require_extension(const PlannerConfig& config, const loader::AbiDomain& domain,
                       const char* extension, Find&& find) {
  decltype(find(domain)) found;
  try {
    found = find(domain);
  } catch (const loader::PluginError& ex) {
    throw InputError(config.location.where() + ": planner '" + config.label + "': " + ex.what());
  }
  if (!found)
    throw InputError(config.location.where() + ": " +
                     missing_extension(config.label, config.algorithm, extension, domain));
  return found;
}

// A continuous planner's solved result from its path `out.points`: path_length, the cost as
// the sum of the domain's motion costs, status solved.
void fill_continuous_result(PlannerResult& out, const ContinuousSpace& space);

// Independent check of a continuous path (`points`: count * dimension values): it begins at the
// start state's point, every point is valid, every motion between consecutive points is valid
// by the domain's own motion check, it ends in the goal, and the costs of its motions (in the
// domain's metric) sum to `cost` within 1e-9 relative. Empty when all holds; else why not.
std::string check_continuous_path(const ContinuousSpace& space, const std::vector<double>& points,
                                  const int32_t* start, double cost);

}  // namespace mra::host
