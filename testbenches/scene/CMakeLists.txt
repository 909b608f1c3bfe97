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
# `blinkspot render` / `blinkspot eval` end to end (the built binary).
if(TARGET blinkspot_scene AND TARGET blinkspot)
  blinkspot_catch_test(NAME test_scene_cli SOURCES test_scene_cli.cpp)
  add_dependencies(test_scene_cli blinkspot)
  target_compile_definitions(test_scene_cli PRIVATE
    BLINKSPOT_EXE="$<TARGET_FILE:blinkspot>"
    SCENE_CLI_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/cli_work")
endif()
