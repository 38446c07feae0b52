// The domain adapter's extension tables (core/src/loader/planner_adapter.cpp), as a planner
// plugin sees them: each forwards through the host's checked readers (loader/extensions.hpp),
// a missing extension is NULL with the domain named in last_error, a bad value fails the call
// with the domain's message, a caller's smaller capacity gets a prefix, and the SDK's views
// (sdk/ext/*_view.hpp) throw what a failed call says. Run on the real grid2d and grid3d plugins
// and one misbehaving fixture.
#include <catch2/catch.hpp>

#include "host_run.hpp"

#include <mra/loader/planner_adapter.hpp>
#include <mra/sdk/domain_view.hpp>
#include <mra/sdk/ext/continuous_space_view.hpp>
#include <mra/sdk/ext/grid_occupancy_view.hpp>
#include <mra/sdk/ext/projection_view.hpp>

#include <support/maps.hpp>
#include <support/temp_dir.hpp>

#include <string>
#include <vector>

namespace {

using mra::test::Run;
using mra::test::write_experiment;

std::string last_error(const mra_domain* d) {
  char text[1024] = {0};
  mra_error error{sizeof(mra_error), {text, sizeof text}, nullptr};
  d->last_error(d, &error);
  return text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string open_map(int side) {
  return mra::test::octile_map(std::vector<std::string>(side, std::string(side, '.')));
}

const char* kAStar = "planners:\n  - {label: A, algorithm: astar}\n";

}  // namespace

TEST_CASE("the adapter offers grid2d's continuous space and occupancy, checked, and no projection",
          "[baselines][adapter]") {
  mra::test::TempDir dir("mra-adapter-");
  const std::string map = dir.write("o.map", open_map(16));
  Run run(write_experiment(dir,
                           std::string("domain:\n  plugin: ") + MRA_GRID2D_PLUGIN +
                               "\n  config: {map: " + map + ", resolutions: [1]}\n",
                           "problems: {kind: list, problems: [{start: [1, 2], goal: [9, 9]}]}\n",
                           kAStar));
  run.resolved.domain->set_problem(0);
  mra::loader::DomainAdapter adapter(*run.resolved.domain);
  const mra_domain* d = adapter.raw();

  CHECK(d->get_extension(d, MRA_EXTENSION_PROJECTION) == nullptr);
  CHECK(last_error(d) == "domain 'grid2d' does not provide mra.projection/1");
  CHECK(d->get_extension(d, "mra.no_such_extension/1") == nullptr);

  const auto* cs = static_cast<const mra_continuous_space_extension*>(
      d->get_extension(d, MRA_EXTENSION_CONTINUOUS_SPACE));
  REQUIRE(cs != nullptr);
  mra_continuous_info info{};
  info.struct_size = sizeof info;
  REQUIRE(cs->get_info(d, &info) == MRA_OK);
  CHECK(info.dimension == 2);
  CHECK(info.upper[0] == 16.0);
  double point[2] = {0, 0};
  REQUIRE(cs->state_to_point(d, run.resolved.problems[0].start.data(), point) == MRA_OK);
  CHECK(point[0] == 1.5);
  CHECK(point[1] == 2.5);
  const double to[2] = {4.5, 6.5};
  double cost = -1;
  REQUIRE(cs->motion_cost(d, point, to, &cost) == MRA_OK);
  CHECK(cost == Approx(5.0));
  double goal_point[2] = {0, 0};
  mra_continuous_goal goal{sizeof goal, 0, goal_point, 0};
  REQUIRE(cs->get_goal(d, &goal) == MRA_OK);
  CHECK(goal.kind == MRA_CONTINUOUS_GOAL_STATE);
  CHECK(goal_point[0] == 9.5);

  const auto* grid = static_cast<const mra_grid_occupancy_extension*>(
      d->get_extension(d, MRA_EXTENSION_GRID_OCCUPANCY));
  REQUIRE(grid != nullptr);
  uint8_t row[16];
  REQUIRE(grid->read_row(d, 3, 0, 16, row) == MRA_OK);
  CHECK(row[7] == 1);
  // A planner's request off the grid is refused by the adapter, naming the cells.
  CHECK(grid->read_row(d, 3, 10, 7, row) == MRA_ERROR_INVALID_ARGUMENT);
  CHECK(contains(last_error(d), "cells (10..17, 3) leave the 16x16 grid"));
  CHECK(grid->read_row(d, 16, 0, 1, row) == MRA_ERROR_INVALID_ARGUMENT);

  // The views: a missing extension names the planner, the extension and the domain.
  const mra::sdk::DomainView view(d);
  const mra::sdk::ContinuousSpaceView space(view, "algorithm 'x'");
  CHECK(space.dimension() == 2);
  CHECK(space.path_cost(std::vector<double>{1.5, 2.5, 4.5, 6.5, 4.5, 7.5}.data(), 3) ==
        Approx(6.0));
  const mra::sdk::GridOccupancyView occupancy(view, "algorithm 'x'");
  CHECK(occupancy.width() == 16);
  CHECK_THROWS_WITH(occupancy.read_row(20, 0, 1, row), Catch::Contains("leave the 16x16 grid"));
  CHECK_THROWS_WITH(mra::sdk::ProjectionView(view, "algorithm 'x'"),
                    "algorithm 'x' needs extension mra.projection/1, which domain 'grid2d' does "
                    "not provide");
}

TEST_CASE("the adapter's projection gives a caller with less room a prefix of the answer",
          "[baselines][adapter]") {
  mra::test::TempDir dir("mra-adapter-");
  const std::string map = dir.write("o.3dmap", mra::test::voxel_map(8, 8, 8, {}));
  Run run(write_experiment(
      dir,
      std::string("domain:\n  plugin: ") + MRA_GRID3D_PLUGIN + "\n  config: {map: " + map +
          ", resolutions: [1]}\n",
      "problems: {kind: list, problems: [{start: [3, 3, 3], goal: [6, 6, 6]}]}\n", kAStar));
  run.resolved.domain->set_problem(0);
  mra::loader::DomainAdapter adapter(*run.resolved.domain);
  const mra_domain* d = adapter.raw();
  const auto* p =
      static_cast<const mra_projection_extension*>(d->get_extension(d, MRA_EXTENSION_PROJECTION));
  REQUIRE(p != nullptr);
  mra_projection_info info{sizeof info, 0, 0, 0};
  REQUIRE(p->get_info(d, &info) == MRA_OK);
  const uint32_t words = run.resolved.domain->state_words();
  std::vector<int32_t> low(info.low_words);
  REQUIRE(p->project(d, run.resolved.problems[0].start.data(), low.data()) == MRA_OK);

  std::vector<int32_t> all(size_t(info.max_lifted) * words), one(words);
  uint32_t all_count = 0, one_count = 0;
  REQUIRE(p->lift(d, low.data(), info.max_lifted, all.data(), &all_count) == MRA_OK);
  REQUIRE(all_count > 1);  // an open column: every height over the cell
  REQUIRE(p->lift(d, low.data(), 1, one.data(), &one_count) == MRA_OK);
  CHECK(one_count == 1);
  CHECK(std::equal(one.begin(), one.end(), all.begin()));

  std::vector<int32_t> moves(size_t(info.max_low_successors) * info.low_words),
      first(info.low_words);
  std::vector<double> costs(info.max_low_successors);
  double first_cost = 0;
  uint32_t move_count = 0, first_count = 0;
  REQUIRE(p->expand_low(d, low.data(), info.max_low_successors, moves.data(), costs.data(),
                        &move_count) == MRA_OK);
  REQUIRE(move_count == 8);  // the ground plane's 8-connected moves
  REQUIRE(p->expand_low(d, low.data(), 1, first.data(), &first_cost, &first_count) == MRA_OK);
  CHECK(first_count == 1);
  CHECK(std::equal(first.begin(), first.end(), moves.begin()));
  CHECK(first_cost == costs[0]);

  const mra::sdk::DomainView view(d);
  const mra::sdk::ProjectionView projection(view, "algorithm 'x'");
  CHECK(projection.low_words() == info.low_words);
  CHECK(projection.lift(low.data(), all.data()) == all_count);
}

TEST_CASE("a bad value through the adapter fails the call with the domain's message",
          "[baselines][adapter][bad]") {
  mra::test::TempDir dir("mra-adapter-");
  const std::string map = dir.write("o.map", open_map(16));
  Run run(write_experiment(
      dir,
      std::string("domain:\n  plugin: ") + MRA_BAD_DOMAIN_DIR +
          "/baselines_bad_nan_cost.so\n  config: {map: " + map + ", resolutions: [1]}\n",
      "problems: {kind: list, problems: [{start: [1, 2], goal: [9, 9]}]}\n", kAStar));
  run.resolved.domain->set_problem(0);
  mra::loader::DomainAdapter adapter(*run.resolved.domain);
  const mra_domain* d = adapter.raw();
  const auto* cs = static_cast<const mra_continuous_space_extension*>(
      d->get_extension(d, MRA_EXTENSION_CONTINUOUS_SPACE));
  REQUIRE(cs != nullptr);
  const double from[2] = {1.5, 2.5}, to[2] = {4.5, 6.5};
  double cost = 7;
  CHECK(cs->motion_cost(d, from, to, &cost) != MRA_OK);
  const std::string said = last_error(d);
  CHECK(contains(said, "domain 'baselines_bad'"));
  CHECK(contains(said, "mra.continuous_space/1 motion_cost: the cost from (1.5, 2.5)"));
  CHECK(contains(said, "is nan"));
  const mra::sdk::DomainView view(d);
  const mra::sdk::ContinuousSpaceView space(view, "algorithm 'x'");
  CHECK_THROWS_WITH(space.motion_cost(from, to), Catch::Contains("is nan"));
}
