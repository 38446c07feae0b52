# The robot model library (mra_arm_model); see arm_model.hpp. Static and position-independent:
# the pr2arm plugin links it in.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(Bullet REQUIRED)
find_package(assimp REQUIRED)

# CMake's FindBullet module gives variables, not targets. Debian's default Bullet is single
# precision; BT_USE_DOUBLE_PRECISION is never defined, so headers and libraries agree.
set(MRA_BULLET_INCLUDE_DIR ${BULLET_INCLUDE_DIR})

add_library(mra_arm_model STATIC arm_model.hpp urdf_arm.hpp urdf_arm.cpp mesh.hpp mesh.cpp
            input_file.hpp input_file.cpp
            scene.cpp collision.cpp sphere_batch.hpp sphere_batch.cpp srdf.hpp srdf.cpp moveit_scene.hpp moveit_scene.cpp)
set_target_properties(mra_arm_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(mra_arm_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(mra_arm_model SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS}
                           ${MRA_BULLET_INCLUDE_DIR})
target_link_libraries(mra_arm_model
  PUBLIC Eigen3::Eigen mra_moveit_files
  PRIVATE mra::config_tree mra::plugin_api yaml-cpp ${urdfdom_LIBRARIES} assimp::assimp tinyxml2
          ${BULLET_COLLISION_LIBRARY} ${BULLET_MATH_LIBRARY})
