target_sources(tripla_core PRIVATE build_sah.cpp collapse_wide.cpp presplit.cpp)
# PUBLIC: leaf_records.h (a header the tools and tests include) runs its loop with TBB.
target_link_libraries(tripla_core PUBLIC TBB::tbb)
