target_sources(tripla_core PRIVATE discrete_cdf.cpp distribution_2d.cpp)
