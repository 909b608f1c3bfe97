# blinkspot_host: record reader, patterns, tracking, ID decoding, triangulation, file formats.
file(GLOB BLINKSPOT_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(blinkspot_host STATIC ${BLINKSPOT_HOST_SOURCES})
target_include_directories(blinkspot_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                 ${OpenCV_INCLUDE_DIRS})
target_link_libraries(blinkspot_host PUBLIC blinkspot_cmodel ${OpenCV_LIBS} Eigen3::Eigen)
blinkspot_warnings(blinkspot_host)
