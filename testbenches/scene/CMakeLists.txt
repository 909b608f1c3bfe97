# The scene simulator: geometry against closed-form cases, scene files, determinism; and the
# end-to-end regression (render -> pipeline -> host -> 3D) on short sequences.
if(TARGET blinkspot_scene)
  blinkspot_catch_test(NAME test_scene_render SOURCES test_scene_render.cpp LIBS blinkspot_scene)
  target_compile_definitions(test_scene_render PRIVATE
    SCENE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_eval.cpp)
    blinkspot_catch_test(NAME test_scene_eval SOURCES test_scene_eval.cpp LIBS blinkspot_scene)
  endif()
endif()
