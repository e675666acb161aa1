#include "swarmsweep/config/same_libm.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

namespace swarmsweep::config {

void use_the_libm_every_cpu_has(char** argv) {
#if defined(__x86_64__) && defined(__GLIBC__)
  constexpr const char* kDone = "SWARMSWEEP_GENERIC_LIBM";  // set before the re-execution: once only
  if (std::getenv(kDone)) return;
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload && std::strstr(preload, "vgpreload")) return;
  const char* given = std::getenv("GLIBC_TUNABLES");
  std::string tunables = given ? given : "";
  if (tunables.find("glibc.cpu.hwcaps=") != std::string::npos) return;
  tunables += (tunables.empty() ? "" : ":") + std::string("glibc.cpu.hwcaps=-FMA,-FMA4");
  ::setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
  ::setenv(kDone, "1", 1);
  ::execv("/proc/self/exe", argv);
  std::cerr << "warning: cannot re-execute with the libm of CPUs without FMA (" << std::strerror(errno)
            << "): results may differ from theirs in the last bit\n";
  if (given) ::setenv("GLIBC_TUNABLES", given, 1);
  else ::unsetenv("GLIBC_TUNABLES");
#else
  (void)argv;
#endif
}

}  // namespace swarmsweep::config
