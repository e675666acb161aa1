// Prints sin and exp of two inputs whose results differ in the last bit between glibc's FMA
// variants and the others (found by search, glibc 2.36), then its arguments: tests/support/
// libm_same.sh checks that use_the_libm_every_cpu_has() gives the FMA-free results, keeping them.
// --native: without it, as this CPU's libm computes.
#include "swarmsweep/config/same_libm.hpp"

#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  const bool native = argc > 1 && std::string(argv[1]) == "--native";  // this CPU's own libm
  if (!native) swarmsweep::config::use_the_libm_every_cpu_has(argv);
  volatile double x = -0x1.15856ce74c54ep+1, y = 0x1.3e3062faaa198p+0;  // volatile: computed at run time
  std::printf("%a %a", std::sin(x), std::exp(y));
  for (int i = 1; i < argc; ++i) std::printf(" %s", argv[i]);
  std::printf("\n");
}
