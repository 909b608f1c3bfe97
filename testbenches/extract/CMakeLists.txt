# `blinkspot extract` end to end: runs the built binary on small generated PGM/PNG/raw files.
blinkspot_catch_test(NAME test_extract_cli SOURCES test_extract_cli.cpp
                     LIBS blinkspot_cmodel ${OpenCV_LIBS})
target_include_directories(test_extract_cli PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(test_extract_cli blinkspot)
target_compile_definitions(test_extract_cli PRIVATE
  BLINKSPOT_EXE="$<TARGET_FILE:blinkspot>"
  EXTRACT_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
if(TARGET blinkspot_rtl_engine)
  target_compile_definitions(test_extract_cli PRIVATE HAVE_BLINKSPOT_RTL_ENGINE=1)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/cmodel/src/model_engine.cpp)
  target_compile_definitions(test_extract_cli PRIVATE HAVE_BLINKSPOT_MODEL_ENGINE=1)
endif()
