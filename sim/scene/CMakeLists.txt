# blinkspot_scene: the camera-projector scene simulator and the end-to-end evaluation
# (docs/scene.md).
file(GLOB BLINKSPOT_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(blinkspot_scene STATIC ${BLINKSPOT_SCENE_SOURCES})
target_include_directories(blinkspot_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(blinkspot_scene PUBLIC blinkspot_host blinkspot_cmodel ${OpenCV_LIBS}
                                             Eigen3::Eigen Threads::Threads)
blinkspot_warnings(blinkspot_scene)

# scene_reference_check: the renderer against its exact-reference mode (docs/results/renderer.md).
add_executable(scene_reference_check tools/scene_reference_check.cpp)
target_link_libraries(scene_reference_check PRIVATE blinkspot_scene)
blinkspot_warnings(scene_reference_check)
