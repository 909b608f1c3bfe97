# testbenches/: one folder per area, each with its own CMakeLists.txt.

# The main of every Catch2 test binary (catch_main.cpp says why it is not Catch2WithMain).
add_library(blinkspot_catch_main STATIC catch_main.cpp)
target_link_libraries(blinkspot_catch_main PUBLIC Catch2::Catch2)

file(GLOB BLINKSPOT_TB_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${BLINKSPOT_TB_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
