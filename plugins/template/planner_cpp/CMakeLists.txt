cmake_minimum_required(VERSION 3.16)
project(mra_template_planner LANGUAGES CXX)

find_package(mra 0.1 REQUIRED)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
mra_add_plugin(template_gbfs gbfs.cpp)
target_compile_options(template_gbfs PRIVATE -Wall -Wextra -pedantic)
