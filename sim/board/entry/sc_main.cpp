// sc_main.cpp: libsystemc.so carries a main() that calls sc_main(), so every program linking
// SystemC must define sc_main even when, like blinkspot, it has its own main() and starts the
// simulation through run_board(). The SystemC library's main() is never the entry point of our
// executables; if some program did enter here, it says so instead of doing nothing.
#include <cstdio>
#include <systemc>

extern "C" int sc_main(int, char*[]) {
  std::fprintf(stderr,
               "blinkspot board: this program has no SystemC sc_main; boards are run through "
               "blinkspot::board::run_board()\n");
  return 1;
}
