target_sources(tripla_core PRIVATE alias_table.cpp)
