# The search engine's planners (mra, wa, wa_mr, astar) as one planner plugin library, built as a
# third party's would be: against the SDK and the installed engine headers only.
mra_add_plugin(engine plugin.cpp engine_planner.cpp)
target_link_libraries(engine PRIVATE mra::search)
