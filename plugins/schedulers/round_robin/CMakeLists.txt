mra_add_plugin(round_robin round_robin.cpp)
