# The `blinkspot` command: one executable, one source file per subcommand (cmd_*.cpp), each
# registering itself with BLINKSPOT_COMMAND (command.hpp). Added after sim/ so that the
# optional engines and the scene simulator are known here.
file(GLOB BLINKSPOT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(blinkspot ${BLINKSPOT_CLI_SOURCES})
target_link_libraries(blinkspot PRIVATE blinkspot_host blinkspot_cmodel)
foreach(optional blinkspot_rtl_engine blinkspot_scene blinkspot_board)
  if(TARGET ${optional})
    target_link_libraries(blinkspot PRIVATE ${optional})
    string(TOUPPER ${optional} upper)
    target_compile_definitions(blinkspot PRIVATE HAVE_${upper}=1)
  endif()
endforeach()
blinkspot_warnings(blinkspot)
# The cycle-model engine (`blinkspot extract --engine model`) exists once
# cmodel/src/model_engine.cpp does; until then the command says it was not built.
if(EXISTS ${PROJECT_SOURCE_DIR}/cmodel/src/model_engine.cpp)
  target_compile_definitions(blinkspot PRIVATE HAVE_BLINKSPOT_MODEL_ENGINE=1)
endif()
