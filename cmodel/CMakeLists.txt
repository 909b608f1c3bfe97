# blinkspot_cmodel: the record format, the cycle-accurate model of every RTL module, and the
# frame-level fast path.
file(GLOB BLINKSPOT_CMODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(blinkspot_cmodel STATIC ${BLINKSPOT_CMODEL_SOURCES})
target_include_directories(blinkspot_cmodel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
blinkspot_warnings(blinkspot_cmodel)
