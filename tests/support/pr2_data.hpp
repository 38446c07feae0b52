// The PR2 description in the public data, which the arm tests need: when it is absent they warn
// and return (Catch2 v2 has no SKIP), so a checkout without ../shared still passes.
#pragma once

#include <catch2/catch.hpp>
#include <support/shared_data.hpp>

#include <filesystem>

namespace mra::test {

inline bool have_pr2() {
  if (std::filesystem::exists(shared_data_file("pr2/pr2_description/urdf", "robot.xml")))
    return true;
  WARN("skipped: no PR2 description under " << shared_data_dir());
  return false;
}

}  // namespace mra::test
