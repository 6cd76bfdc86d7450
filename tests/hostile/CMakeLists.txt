# Hostile input and faults, third pass: one script per group of items, one ctest entry per
# item (tripla_hostile3_<group>_<item>). Each group registers its entries in <group>.cmake.
foreach(_group outputs inputs memory options)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${_group}.cmake OPTIONAL)
endforeach()
