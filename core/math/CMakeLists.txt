target_sources(tripla_core PRIVATE float_bits.cpp)
