target_sources(tripla_core PRIVATE discrete_cdf.cpp discrete_cdf_lanes.cpp distribution_2d.cpp)
