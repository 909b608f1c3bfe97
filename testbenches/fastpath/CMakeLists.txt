# The fast path against an independent oracle (OpenCV connectedComponents on the cell map).
blinkspot_catch_test(NAME test_fastpath SOURCES test_fastpath.cpp oracle.cpp
                     LIBS blinkspot_cmodel ${OpenCV_LIBS})
target_include_directories(test_fastpath PRIVATE ${OpenCV_INCLUDE_DIRS})

# The same tests on the fast path's other code paths (the library picks AVX2/PCLMUL at run time
# on this machine): SSE2 only, and plain C++ only.
foreach(variant sse2 scalar)
  set(t test_fastpath_${variant})
  blinkspot_catch_test(NAME ${t}
    SOURCES test_fastpath.cpp oracle.cpp ${PROJECT_SOURCE_DIR}/cmodel/src/fast_path.cpp
            ${PROJECT_SOURCE_DIR}/cmodel/src/record.cpp
    LIBS ${OpenCV_LIBS})
  target_include_directories(${t} PRIVATE ${OpenCV_INCLUDE_DIRS}
                                          ${PROJECT_SOURCE_DIR}/cmodel/include)
endforeach()
target_compile_definitions(test_fastpath_sse2 PRIVATE BLINKSPOT_FAST_NO_DISPATCH=1)
target_compile_definitions(test_fastpath_scalar PRIVATE BLINKSPOT_FAST_SCALAR=1)
