// catch_main.cpp: the Catch2 v2 main of every test binary, instead of Debian's prebuilt
// Catch2WithMain. Its console reporter is built for 80 columns, and a failure of a test with a
// long name and an INFO message then aborts in TextFlow (`m_width > m_indent`) before printing
// what failed: CTest shows "Subprocess aborted" instead of the expected and actual values.
// A wide console keeps every failure readable.
#define CATCH_CONFIG_MAIN
#define CATCH_CONFIG_CONSOLE_WIDTH 200
#include <catch2/catch.hpp>
