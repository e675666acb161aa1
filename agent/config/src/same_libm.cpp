#include "swarmsweep/config/same_libm.hpp"

#include <sys/auxv.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

namespace swarmsweep::config {

#if defined(__x86_64__) && defined(__GLIBC__)
namespace {
constexpr const char* kKey = "glibc.cpu.hwcaps=";
constexpr const char* kNoFma = "-FMA,-FMA4";

// GLIBC_TUNABLES with kNoFma at the end of its hwcaps list (added, or appended to the user's own);
// empty if it is there already.
std::string without_fma(const std::string& tunables) {
  const auto at = tunables.find(kKey);
  if (at == std::string::npos) return tunables + (tunables.empty() ? "" : ":") + kKey + kNoFma;
  const auto begin = at + std::strlen(kKey);
  const auto end = std::min(tunables.find(':', begin), tunables.size());
  const std::string value = tunables.substr(begin, end - begin);
  const std::string tail = kNoFma;
  if (value.size() >= tail.size() && value.compare(value.size() - tail.size(), tail.size(), tail) == 0) return "";
  return tunables.substr(0, end) + (value.empty() ? "" : ",") + kNoFma + tunables.substr(end);
}
}  // namespace
#endif

void use_the_libm_every_cpu_has(char** argv) {
#if defined(__x86_64__) && defined(__GLIBC__)
  // Setuid or with file capabilities, glibc drops the tunable from the new image's environment:
  // each image would re-execute again, for ever. The guard stops a second try in any case.
  constexpr const char* kTried = "SWARMSWEEP_GENERIC_LIBM_TRIED";
  if (::getauxval(AT_SECURE) || std::getenv(kTried)) return;
  const char* given = std::getenv("GLIBC_TUNABLES");
  const std::string wanted = without_fma(given ? given : "");
  if (wanted.empty()) return;  // in effect already
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload && std::strstr(preload, "vgpreload")) return;  // valgrind: the new image would run outside it
  std::error_code error;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error || self.filename().string().rfind("ld-linux", 0) == 0) {  // run as `ld-linux... ./program`
    std::cerr << "warning: not re-executed with the libm of CPUs without FMA: results may differ from theirs "
                 "in the last bit\n";
    return;
  }
  ::setenv("GLIBC_TUNABLES", wanted.c_str(), 1);
  ::setenv(kTried, "1", 1);
  ::execv("/proc/self/exe", argv);
  std::cerr << "warning: cannot re-execute with the libm of CPUs without FMA (" << std::strerror(errno)
            << "): results may differ from theirs in the last bit\n";
  if (given) ::setenv("GLIBC_TUNABLES", given, 1);
  else ::unsetenv("GLIBC_TUNABLES");
  ::unsetenv(kTried);
#else
  (void)argv;
#endif
}

}  // namespace swarmsweep::config
