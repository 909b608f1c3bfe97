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

# blinkspot_rtl_digest(OUT_VAR)
# A Verilator define whose value is a digest of every RTL source (rtl/*.v, rtl/include/*.vh), for
# the command line of every verilate() call, with those sources as configure dependencies. Why:
# Verilator's CMake package (5.006) runs Verilator at configure time only when the command line
# changes, and takes the list of generated C++ files from that run; the build re-runs Verilator
# after an RTL edit but keeps compiling the old list. An edit that changes the list (Verilator
# splits a large module into a number of files that varies with its code) then failed the next
# build once, on a stale file of the old list, until a second build had re-run CMake. With the
# digest, the first build after an edit re-runs CMake, and Verilator with it, and the list is the
# new one.
function(blinkspot_rtl_digest out_var)
  file(GLOB sources CONFIGURE_DEPENDS ${BLINKSPOT_RTL_DIR}/*.v ${BLINKSPOT_RTL_DIR}/include/*.vh)
  list(SORT sources)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${sources})
  set(hashes "")
  foreach(source IN LISTS sources)
    file(SHA1 ${source} hash)
    string(APPEND hashes "${hash}")
  endforeach()
  string(SHA1 digest "${hashes}")
  set(${out_var} +define+BLINKSPOT_RTL_DIGEST=${digest} PARENT_SCOPE)
endfunction()

# blinkspot_verilator_flags(OUT_VAR)
# The Verilator options of every blinkspot_top build, from sim/verilator_flags.vc (also read by
# scripts/rtl_speed_probe.sh), as a list: its lines without the // comment lines. CMake runs
# again when the file changes, so that a changed option re-verilates.
function(blinkspot_verilator_flags out_var)
  set(file ${PROJECT_SOURCE_DIR}/sim/verilator_flags.vc)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(STRINGS ${file} lines REGEX "^[ \t]*[^/ \t]")
  set(flags "")
  foreach(line IN LISTS lines)
    separate_arguments(words UNIX_COMMAND "${line}")
    list(APPEND flags ${words})
  endforeach()
  set(${out_var} ${flags} PARENT_SCOPE)
endfunction()
