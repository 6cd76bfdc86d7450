# Sanitized, the energy sweeps (hundreds of configurations at 40000-100000 samples each: 44 %
# of this executable's sanitized CPU, 25.1 -> 14.2 s) are left out: every lobe they sample
# (coat, sheen, both, the dielectric smooth, rough and thin-walled) is sampled and evaluated
# by the sanitized chi-square, reciprocity and smooth-limit tests, and the `ci` workflow runs
# the sweeps.
tripla_add_tests(tripla_tests_shading LABEL quick TIMEOUT 60 SANITIZED_COST 20
    SANITIZED_SUBSET "-GltfBsdf.PdfIntegratesToSampleSuccessRate:GltfLayers.WhiteClearcoatOverWhiteDoesNotGainEnergy:GltfLayers.WhiteSheenOverWhiteDoesNotGainEnergy:DielectricBsdf.WhiteFurnaceNeverGainsEnergy"
    SOURCES
    frame_test.cpp
    lambert_lanes_test.cpp
    gltf_base_lanes_test.cpp
    dielectric_lanes_test.cpp
    ggx_test.cpp
    bsdf_gltf_test.cpp
    bsdf_layers_test.cpp
    dielectric_test.cpp
    normal_mapping_test.cpp)
# Not sanitized (tests/CMakeLists.txt): a sweep of the BSDF code that tripla_tests_shading runs
# under the sanitizers, at many more samples.
tripla_add_tests(tripla_tests_shading_slow LABEL slow TIMEOUT 600 NOT_SANITIZED SOURCES
    bsdf_furnace_sweep_test.cpp)
