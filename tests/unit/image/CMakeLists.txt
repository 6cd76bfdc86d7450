tripla_add_tests(tripla_tests_image LABEL quick TIMEOUT 60 SOURCES
    atomic_file_test.cpp
    film_test.cpp
    exr_io_test.cpp
    exr_header_scan_test.cpp
    image_metrics_test.cpp
    box_downsample_test.cpp)
