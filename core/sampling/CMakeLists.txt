target_sources(tripla_core PRIVATE alias_table.cpp distribution_2d.cpp)
