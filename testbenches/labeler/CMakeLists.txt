# testbenches/labeler: bs_labeler co-simulation (Verilated RTL vs the C++ twin, every output
# every clock) and the OpenCV connected-component oracle. Without BLINKSPOT_WITH_RTL the same
# tests run on the twin alone (oracle checks only).

# labeler_test(NAME src [VERILATOR_ARGS ...]): a Catch2 test executable; the project warnings
# apply to the test source only, not to the Verilator-generated code.
function(labeler_test name src)
  cmake_parse_arguments(T "" "" "VERILATOR_ARGS" ${ARGN})
  # The twin is compiled in directly (it is also part of blinkspot_cmodel), so that these tests
  # depend on the labeler's own files only.
  add_executable(${name} ${src} ${PROJECT_SOURCE_DIR}/cmodel/src/bs_labeler.cpp)
  target_link_libraries(${name} PRIVATE ${OpenCV_LIBS} blinkspot_catch_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/cmodel/include ${OpenCV_INCLUDE_DIRS})
  set(warn -Wall -Wextra)
  if(BLINKSPOT_WERROR)
    list(APPEND warn -Werror)
  endif()
  set_source_files_properties(${src} TARGET_DIRECTORY ${name} PROPERTIES COMPILE_OPTIONS "${warn}")
  if(BLINKSPOT_WITH_RTL)
    target_compile_definitions(${name} PRIVATE LABELER_WITH_RTL)
    verilate(${name}
      SOURCES ${BLINKSPOT_RTL_DIR}/bs_labeler.v ${BLINKSPOT_RTL_DIR}/bs_sdp_ram.v
      TOP_MODULE bs_labeler PREFIX Vbs_labeler
      INCLUDE_DIRS ${BLINKSPOT_RTL_DIR}/include
      VERILATOR_ARGS -DBS_LABELER_CHECKS -Wno-fatal ${BLINKSPOT_RTL_DIGEST_DEFINE}
                     ${T_VERILATOR_ARGS})
  endif()
  # Without the RTL the same cases check the twin against the oracle only: their CTest names say
  # so, since many of them name the RTL-against-twin comparison they then skip.
  set(prefix "${name}:")
  if(NOT BLINKSPOT_WITH_RTL)
    set(prefix "${name}_twin_only_no_rtl:")
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${prefix}" EXTRA_ARGS -w NoTests
                       PROPERTIES TIMEOUT 600)
endfunction()

labeler_test(test_labeler test_labeler.cpp)
labeler_test(test_labeler_small test_labeler_small.cpp
  VERILATOR_ARGS -GMAX_WIDTH=128 -GMAX_HEIGHT=64 -GMAX_LABELS=16)
labeler_test(test_labeler_wide test_labeler_wide.cpp
  VERILATOR_ARGS -GMAX_WIDTH=2048 -GMAX_HEIGHT=2048)

# The hidden [.long] cases (docs/labeler.md, Tests: about 5 minutes of one core in all), one CTest
# entry per binary that has them; -w NoTests fails the entry if the tag matches nothing.
if(BLINKSPOT_WITH_LONG_TESTS)
  foreach(name test_labeler test_labeler_small)
    add_test(NAME ${name}:long_regressions_tagged_long COMMAND ${name} "[.long]" -w NoTests)
    set_tests_properties(${name}:long_regressions_tagged_long PROPERTIES TIMEOUT 1200)
  endforeach()
endif()
