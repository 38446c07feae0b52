cmake_minimum_required(VERSION 3.16)
project(mra_template_domain LANGUAGES C)

# Only the installed SDK is needed: mra::plugin_api (headers) and mra_add_plugin().
find_package(mra 0.1 REQUIRED)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
mra_add_plugin(template_room room.c)
target_compile_options(template_room PRIVATE -Wall -Wextra -pedantic)
target_link_libraries(template_room PRIVATE m)
