# Shared build settings for blinkspot targets.

# Warnings for the project's own C++ code.
function(blinkspot_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(BLINKSPOT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# blinkspot_catch_test(NAME SOURCES src... LIBS lib...)
# A Catch2 v2 test executable whose test cases CTest discovers one by one.
function(blinkspot_catch_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} blinkspot_catch_main)
  blinkspot_warnings(${T_NAME})
  # -w NoTests: a name CTest splits (a ';' in a TEST_CASE name) matches no test case and fails
  # instead of passing with nothing run.
  catch_discover_tests(${T_NAME} TEST_PREFIX "${T_NAME}:" EXTRA_ARGS -w NoTests
                       PROPERTIES TIMEOUT 600)
endfunction()
