blinkspot_catch_test(NAME test_record SOURCES test_record.cpp LIBS blinkspot_cmodel)
blinkspot_catch_test(NAME test_top_params SOURCES test_top_params.cpp LIBS blinkspot_cmodel)
# The latency bound of early emission (docs/pipeline.md): the whole model at the pins (bench:
# latency_bench.hpp, shared with testbenches/cosim/test_latency_bound_rtl), on the
# labeler's directed patterns (testbenches/labeler/patterns.hpp, OpenCV flag maps).
blinkspot_catch_test(NAME test_latency_bound SOURCES test_latency_bound.cpp
                     LIBS blinkspot_cmodel ${OpenCV_LIBS})
target_include_directories(test_latency_bound PRIVATE ${OpenCV_INCLUDE_DIRS}
                           ${PROJECT_SOURCE_DIR}/testbenches/labeler)
