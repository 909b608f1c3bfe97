# sim/: Verilator harnesses (co-simulation, the rtl engine) and the camera-projector scene
# simulator. Each part has its own folder with its own CMakeLists.txt.
foreach(part cosim scene board)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
