// The operating system's floor for a lockstep of N processes on this machine: one parent and N
// children joined by plain pipes; each step the parent writes one byte to every child and waits
// for one byte back from each. No serialisation, no middleware: what is left is the wake-ups and
// context switches that any one-process-per-agent lockstep pays. deploy/bench.sh measures it in
// the same run as the DDS lockstep it bounds.
#include "swarmsweep/config/app.hpp"

#include <CLI/CLI.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <vector>

namespace {

bool write_byte(int fd) {
  const char b = 1;
  return ::write(fd, &b, 1) == 1;
}

bool read_byte(int fd) {
  char b;
  return ::read(fd, &b, 1) == 1;
}

// A child: echo every byte until the parent closes its pipe.
[[noreturn]] void echo(int in, int out) {
  while (read_byte(in)) {
    if (!write_byte(out)) break;
  }
  _exit(0);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Lockstep over plain pipes: N processes, one byte each way per step; prints steps per second."};
  int agents = 25;
  int steps = 2000;
  bool json = false;
  app.add_option("--agents", agents, "processes (default 25)")->transform(swarmsweep::config::whole_number_in(1, 10000));
  app.add_option("--steps", steps, "lockstep steps (default 2000)")->transform(swarmsweep::config::whole_number_in(1, 100000000));
  app.add_flag("--json", json, "print {\"agents\", \"steps\", \"wall_s\", \"steps_per_s\"}");
  if (const auto code = swarmsweep::config::parse_command_line(app, argc, argv, "pipe_floor")) return *code;

  std::vector<int> to_child, from_child;
  std::vector<pid_t> children;
  for (int i = 0; i < agents; ++i) {
    int down[2], up[2];
    if (pipe(down) != 0 || pipe(up) != 0) {
      std::fprintf(stderr, "pipe_floor: cannot create pipes for %d processes (too many open files?)\n", agents);
      return 1;
    }
    const pid_t pid = fork();
    if (pid < 0) {
      std::fprintf(stderr, "pipe_floor: cannot fork process %d\n", i);
      return 1;
    }
    if (pid == 0) {
      for (int fd : to_child) close(fd);
      for (int fd : from_child) close(fd);
      close(down[1]);
      close(up[0]);
      echo(down[0], up[1]);
    }
    close(down[0]);
    close(up[1]);
    to_child.push_back(down[1]);
    from_child.push_back(up[0]);
    children.push_back(pid);
  }
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) {
    for (int fd : to_child) {
      if (!write_byte(fd)) return 1;
    }
    for (int fd : from_child) {
      if (!read_byte(fd)) return 1;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (int fd : to_child) close(fd);
  for (pid_t pid : children) waitpid(pid, nullptr, 0);
  const double rate = steps / wall;
  if (json) {
    std::printf("{\"agents\": %d, \"steps\": %d, \"wall_s\": %.6f, \"steps_per_s\": %.1f}\n", agents, steps, wall, rate);
  } else {
    std::printf("pipe floor, %d processes: %d steps in %.3f s = %.0f steps/s\n", agents, steps, wall, rate);
  }
  return 0;
}
