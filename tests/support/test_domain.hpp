// A DDS domain that no concurrent test uses, for every test that opens DDS. gtest_discover_tests
// makes each TEST a process of its own and `ctest -j` runs them side by side, so a fixed domain
// lets one test hear another's samples. A TestDomain takes the first domain of 200..232 (the unit
// tests' range: the integration scenarios use fixed domains of 150..199, deploy/lib/launch.sh's
// free_domain 100..199, experiments 120 and up) whose lock file,
// /tmp/swarmsweep-test-domain-<N>.lock, it can flock exclusively, and holds that lock until it is
// destroyed or the process ends (a killed test frees its domain too). It also passes over a domain
// whose discovery ports (7400 + 250 N multicast, 7410 + 250 N for participant 0) some socket on this
// machine has bound, so that a demo or a fault campaign on that domain, which takes no lock, is
// not joined either. Declare it before the participants, so that they are gone before it is.
//
//   testing_support::TestDomain domain;
//   dds::Participant a(domain.id(), "a");
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace swarmsweep::testing_support {

inline constexpr int kFirstTestDomain = 200;
inline constexpr int kLastTestDomain = 232;  // the highest domain of Fast DDS's default port mapping

// The local ports of every UDP socket of this network namespace (/proc/net/udp and udp6).
inline std::set<int> bound_udp_ports() {
  std::set<int> ports;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot, local;
      fields >> slot >> local;  // "  12: 0100007F:1CEB ..."
      const auto colon = local.rfind(':');
      if (colon == std::string::npos) continue;
      try {
        ports.insert(static_cast<int>(std::stoul(local.substr(colon + 1), nullptr, 16)));
      } catch (const std::exception&) {
      }
    }
  }
  return ports;
}

class TestDomain {
 public:
  // Waits up to `wait` for a free domain of [first, last], then throws std::runtime_error.
  explicit TestDomain(int first = kFirstTestDomain, int last = kLastTestDomain, std::string lock_dir = "/tmp",
                      std::chrono::milliseconds wait = std::chrono::seconds(120))
      : lock_dir_(std::move(lock_dir)) {
    const auto deadline = std::chrono::steady_clock::now() + wait;
    for (;;) {
      const std::set<int> busy = bound_udp_ports();
      for (int d = first; d <= last; ++d) {
        if (busy.count(7400 + 250 * d) || busy.count(7410 + 250 * d)) continue;
        const int fd = lock(d);
        if (fd < 0) continue;
        fd_ = fd;
        id_ = d;
        return;
      }
      if (std::chrono::steady_clock::now() >= deadline) {
        throw std::runtime_error("every test DDS domain " + std::to_string(first) + ".." + std::to_string(last) +
                                 " is in use (locks " + lock_path(first) + " and on, or their discovery ports bound)");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  ~TestDomain() {
    if (fd_ >= 0) ::close(fd_);  // closing the only descriptor of the open file drops its flock
  }
  TestDomain(const TestDomain&) = delete;
  TestDomain& operator=(const TestDomain&) = delete;

  int id() const { return id_; }
  std::string lock_file() const { return lock_path(id_); }

 private:
  std::string lock_path(int d) const { return lock_dir_ + "/swarmsweep-test-domain-" + std::to_string(d) + ".lock"; }

  // A descriptor holding an exclusive flock on domain d's lock file, or -1 when another holds it.
  // flock belongs to the open file: a second TestDomain in the same process is refused as well.
  int lock(int d) const {
    const std::string path = lock_path(d);
    // Open without O_CREAT first: another user's file in sticky /tmp cannot be opened with O_CREAT
    // where fs.protected_regular is set, but it can be opened read-only, which is enough to flock.
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 && errno == ENOENT) fd = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return -1;
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      return -1;
    }
    return fd;
  }

  std::string lock_dir_;
  int fd_ = -1;
  int id_ = -1;
};

}  // namespace swarmsweep::testing_support
