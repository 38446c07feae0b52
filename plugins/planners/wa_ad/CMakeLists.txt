# WA-AD as a planner plugin, built against the SDK and the installed engine headers (its hybrid
# and tracking searches use the engine's state table and indexed heap).
mra_add_plugin(wa_ad wa_ad.cpp)
target_link_libraries(wa_ad PRIVATE mra::search)
