// The operating system's floor for a lockstep of N processes on this machine: one parent and N
// children; each step the parent sends a message to every child and waits for one back from each.
// No serialisation, no middleware: what is left is the system calls, wake-ups and context switches
// that any one-process-per-agent lockstep pays.
//   pipes (default): a pair of pipes per child, one byte each way unless told otherwise.
//   udp: loopback datagrams, as Fast DDS's UDP transport sends them: a socket per child, one socket
//        in the parent that every answer reaches (the world's one receive port). Given the sizes of
//        the lockstep's own samples, it is the floor of the DDS lockstep's transport itself.
// deploy/bench.sh measures both in the same run as the lockstep they bound.
#include "swarmsweep/config/app.hpp"

#include <CLI/CLI.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct Options {
  std::string transport = "pipes";
  int agents = 25;
  int steps = 2000;
  int down_bytes = 1;
  int up_bytes = 1;
};

using Clock = std::chrono::steady_clock;

bool write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w <= 0) return false;
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool read_all(int fd, char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(fd, data, n);
    if (r <= 0) return false;
    data += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// Forks a child that runs `body` and exits; the child dies with the parent, so an error exit or a
// kill of the parent never leaves echoing processes behind.
pid_t fork_child(int index, const std::function<void()>& body) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot fork process " + std::to_string(index) + " (too many processes?)");
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(0);  // the parent died before the line above
    body();
    _exit(0);
  }
  return pid;
}

struct Children {
  std::vector<pid_t> pids;
  ~Children() {
    for (pid_t pid : pids) kill(pid, SIGKILL);
    for (pid_t pid : pids) waitpid(pid, nullptr, 0);
  }
};

double run_pipes(const Options& o) {
  std::vector<int> to_child, from_child;
  Children children;
  for (int i = 0; i < o.agents; ++i) {
    int down[2], up[2];
    if (pipe(down) != 0 || pipe(up) != 0) {
      throw std::runtime_error("cannot create pipes for " + std::to_string(o.agents) + " processes (too many open files?)");
    }
    children.pids.push_back(fork_child(i, [&] {
      for (int fd : to_child) close(fd);
      for (int fd : from_child) close(fd);
      close(down[1]);
      close(up[0]);
      std::vector<char> in(static_cast<std::size_t>(o.down_bytes)), out(static_cast<std::size_t>(o.up_bytes), 1);
      while (read_all(down[0], in.data(), in.size()) && write_all(up[1], out.data(), out.size())) {
      }
    }));
    close(down[0]);
    close(up[1]);
    to_child.push_back(down[1]);
    from_child.push_back(up[0]);
  }
  std::vector<char> out(static_cast<std::size_t>(o.down_bytes), 1), in(static_cast<std::size_t>(o.up_bytes));
  const auto start = Clock::now();
  for (int s = 0; s < o.steps; ++s) {
    for (int fd : to_child) {
      if (!write_all(fd, out.data(), out.size())) throw std::runtime_error("a child's pipe closed");
    }
    for (int fd : from_child) {
      if (!read_all(fd, in.data(), in.size())) throw std::runtime_error("a child's pipe closed");
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  for (int fd : to_child) close(fd);
  return wall;
}

int loopback_socket(sockaddr_in& address) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw std::runtime_error("cannot open a UDP socket (too many open files?)");
  address = {};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    throw std::runtime_error("cannot bind a UDP socket on 127.0.0.1");
  }
  return fd;
}

// The parent's socket holds every answer of a step at once. The kernel charges a datagram the
// slab its bytes and headers were given (the next power of two) plus the socket buffer's own
// bookkeeping, and caps the request at net.core.rmem_max: too small a buffer is refused up front.
int receive_buffer_bytes(int fd, const Options& o) {
  const long long per_answer = static_cast<long long>(std::bit_ceil(static_cast<unsigned>(o.up_bytes) + 512u)) + 512;
  const long long needed = o.agents * per_answer;
  const int request = static_cast<int>(std::min<long long>(2 * needed, 1LL << 30));
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &request, sizeof request);
  int granted = 0;
  socklen_t length = sizeof granted;
  getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &granted, &length);
  if (granted < needed) {
    throw std::runtime_error("the kernel gives the parent's socket " + std::to_string(granted) + " bytes of buffer, too few for " +
                             std::to_string(o.agents) + " answers of " + std::to_string(o.up_bytes) +
                             " bytes: raise net.core.rmem_max");
  }
  return granted;
}

double run_udp(const Options& o) {
  sockaddr_in parent_address;
  const int parent_fd = loopback_socket(parent_address);
  const int buffer = receive_buffer_bytes(parent_fd, o);
  // A lost datagram or a dead child would leave the lockstep waiting for ever. The children wait
  // without a limit: they die with the parent.
  const timeval patience{5, 0};
  setsockopt(parent_fd, SOL_SOCKET, SO_RCVTIMEO, &patience, sizeof patience);
  std::vector<sockaddr_in> child_addresses(static_cast<std::size_t>(o.agents));
  Children children;
  for (int i = 0; i < o.agents; ++i) {
    const int fd = loopback_socket(child_addresses[static_cast<std::size_t>(i)]);
    children.pids.push_back(fork_child(i, [&] {
      close(parent_fd);
      std::vector<char> in(static_cast<std::size_t>(o.down_bytes) + 1), out(static_cast<std::size_t>(o.up_bytes), 1);
      // An empty datagram ends the run.
      while (recv(fd, in.data(), in.size(), 0) > 0) {
        sendto(fd, out.data(), out.size(), 0, reinterpret_cast<const sockaddr*>(&parent_address), sizeof parent_address);
      }
    }));
    close(fd);
  }
  std::vector<char> out(static_cast<std::size_t>(o.down_bytes), 1), in(static_cast<std::size_t>(o.up_bytes) + 1);
  const auto send_all = [&](std::size_t bytes) {
    for (const sockaddr_in& to : child_addresses) {
      if (sendto(parent_fd, out.data(), bytes, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) < 0) {
        throw std::runtime_error("cannot send a UDP datagram on loopback");
      }
    }
  };
  const auto start = Clock::now();
  for (int s = 0; s < o.steps; ++s) {
    send_all(out.size());
    for (int i = 0; i < o.agents; ++i) {
      if (recv(parent_fd, in.data(), in.size(), 0) < 0) {
        throw std::runtime_error("no answer for 5 s at step " + std::to_string(s) + ": a datagram was lost or a process died (" +
                                 std::to_string(buffer) + " bytes of receive buffer for " + std::to_string(o.agents) + " answers)");
      }
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  send_all(0);
  close(parent_fd);
  return wall;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The OS floor of a lockstep: N processes, a message each way per step over plain pipes or loopback UDP; "
               "prints steps per second."};
  Options o;
  bool json = false;
  app.add_option("--transport", o.transport, "pipes (default) or udp")->check(CLI::IsMember({"pipes", "udp"}));
  app.add_option("--agents", o.agents, "processes (default 25)")->transform(swarmsweep::config::whole_number_in(1, 10000));
  app.add_option("--steps", o.steps, "lockstep steps (default 2000)")->transform(swarmsweep::config::whole_number_in(1, 100000000));
  app.add_option("--down-bytes", o.down_bytes, "bytes of each step sent to a process (default 1)")
      ->transform(swarmsweep::config::whole_number_in(1, 65000));
  app.add_option("--up-bytes", o.up_bytes, "bytes of each answer (default 1)")->transform(swarmsweep::config::whole_number_in(1, 65000));
  app.add_flag("--json", json, "print {\"transport\", \"agents\", \"steps\", \"down_bytes\", \"up_bytes\", \"wall_s\", \"steps_per_s\"}");
  if (const auto code = swarmsweep::config::parse_command_line(app, argc, argv, "pipe_floor")) return *code;
  signal(SIGPIPE, SIG_IGN);
  double wall = 0;
  try {
    wall = o.transport == "udp" ? run_udp(o) : run_pipes(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pipe_floor: %s\n", e.what());
    return 1;
  }
  const double rate = o.steps / wall;
  if (json) {
    std::printf("{\"transport\": \"%s\", \"agents\": %d, \"steps\": %d, \"down_bytes\": %d, \"up_bytes\": %d, \"wall_s\": %.6f, "
                "\"steps_per_s\": %.1f}\n",
                o.transport.c_str(), o.agents, o.steps, o.down_bytes, o.up_bytes, wall, rate);
  } else {
    std::printf("%s floor, %d processes: %d steps in %.3f s = %.0f steps/s\n", o.transport == "udp" ? "UDP" : "pipe",
                o.agents, o.steps, wall, rate);
  }
  return 0;
}
