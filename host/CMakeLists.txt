# blinkspot_host: record reader, patterns, tracking, ID decoding, triangulation, file formats.
file(GLOB BLINKSPOT_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(blinkspot_host STATIC ${BLINKSPOT_HOST_SOURCES})
target_include_directories(blinkspot_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                 ${OpenCV_INCLUDE_DIRS})
target_link_libraries(blinkspot_host PUBLIC blinkspot_cmodel ${OpenCV_LIBS} Eigen3::Eigen)
blinkspot_warnings(blinkspot_host)
# The AVX-512 lane type of the triangulation lives only in always-inlined code: GCC's note on the
# ABI of 64-byte vector arguments outside AVX-512 code is noise there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/triangulation.cpp PROPERTIES
                              COMPILE_OPTIONS -Wno-psabi)
endif()
