# The pr2arm domain and plugin; see ../model/arm_model.hpp for what it uses of the robot.
#
# mra_arm_domain holds the domain logic (lattice, heuristics, problems, smoothing, pictures)
# written against the model's contract only, so tests can drive it with an arm model of their
# own; config.cpp (the experiment keys, which load the real model) goes with the plugin.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(mra_arm_domain STATIC
  lattice.cpp lattice.hpp
  workspace.cpp workspace.hpp
  smoothing.cpp smoothing.hpp
  bisection.hpp
  arm_domain.cpp arm_domain.hpp
  continuous.cpp
  projection.cpp
  problems.cpp
  picture.cpp)
target_include_directories(mra_arm_domain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_SOURCE_DIR}/../model)
target_link_libraries(mra_arm_domain PUBLIC mra::plugin_api Eigen3::Eigen
                      PRIVATE mra_picture)

# The plugin needs the robot model library; without it (a tree where model/ builds nothing yet)
# only the domain library and its tests build.
# Two plugins of the same code: `pr2arm` (the PR2's right arm by default) and `arm` (any URDF
# chain, SRDF groups, MoveIt problems). One plugin per module, so two modules.
if(TARGET mra_arm_model)
  foreach(plugin pr2arm arm)
    mra_add_plugin(${plugin} ${plugin}_plugin.cpp config.cpp moveit.cpp)
    target_link_libraries(${plugin} PRIVATE mra_arm_domain mra_arm_model)
  endforeach()
endif()
