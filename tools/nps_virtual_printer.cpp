// A virtual Marlin printer on a pseudo-terminal (being written; this placeholder only refuses to run).
#include <cstdio>
int main() {
  std::fprintf(stderr, "nps_virtual_printer: not built yet\n");
  return 2;
}
