// The local lockstep link's plumbing: a world and the agents on its machine (and network
// namespace) exchange their steps over a pair of pipes per agent instead of DDS. The world
// listens on a Unix socket with an abstract name after its DDS domain, so parallel runs never
// meet and nothing is left in the file system. An agent connects, says hello with its id and
// hands the world its ends of two new pipes (SCM_RIGHTS), then the socket is closed. Pipes,
// because on this machine they cost a lockstep about half what a socket does per message; a
// message is a frame (32-bit length, then the bytes), and the end of a pipe is its peer's death,
// seen at once.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace swarmsweep::protocol {

// One process's ends of a link: it reads frames from read_fd and writes them to write_fd.
struct LinkEnds {
  int read_fd = -1;
  int write_fd = -1;
  bool valid() const { return read_fd >= 0 && write_fd >= 0; }
};
void close_ends(LinkEnds& ends);

// The abstract socket name of the world of DDS domain `domain` (without the leading NUL).
std::string local_link_name(int domain);

// A listening socket, or -1 (errno says why: EADDRINUSE when another world has this domain).
int listen_local_link(int domain);

// The agent's side: joins the world of `domain` on this machine as `agent_id`. Returns the
// agent's ends, or invalid ones when no world listens here.
LinkEnds join_local_link(int domain, int agent_id);

// The world's side: one agent waiting on `listen_fd` (the call blocks unless the listener is
// non-blocking). Returns false when none was waiting; else fills `id` (-1: not a well-formed
// hello, or `peer_uid` not the caller's user) and the world's ends.
struct Joiner {
  int id = -1;
  long peer_uid = -1;
  LinkEnds ends;
};
bool accept_local_link(int listen_fd, Joiner& joiner);

// One frame, written whole; or the reader is gone, or its pipe is full (it stopped reading).
enum class Written { Whole, ReaderGone, Failed };
Written write_frame(int fd, const std::vector<std::uint8_t>& message);

// Collects the bytes of a pipe into whole frames.
class FrameReader {
 public:
  FrameReader();
  // Reads once, after waiting up to timeout_ms for `fd` (-1: no wait, for a non-blocking fd that
  // epoll said is readable, or a blocking read). Returns 1 for some bytes (none from a
  // non-blocking fd with nothing to read), 0 at the end of the pipe, -1 on an error or a frame
  // too long, -2 on time-out.
  int fill(int fd, int timeout_ms);
  // Reads once from a blocking `fd`, without a poll first (the agent's link waits here every
  // step). A signal (interrupt_reads) ends the wait with -3 once `stop` is set; else as fill().
  int fill_blocking(int fd, const std::atomic<bool>& stop);
  // The next whole frame, valid until the next call of either; false if none is complete.
  bool next(const std::uint8_t*& data, std::size_t& size);
  bool broken() const { return too_long_; }  // a frame longer than any step: nothing more is read

 private:
  void compact();
  std::vector<std::uint8_t> buffer_;
  std::size_t head_ = 0, tail_ = 0;
  bool too_long_ = false;
};

// Wakes `thread` from a read in fill_blocking (a no-op signal handler, SIGUSR2, without
// SA_RESTART): the read fails with EINTR. Repeats until `done` is set: a signal that comes just
// before the read starts is not lost.
void interrupt_reads(std::thread& thread, const std::atomic<bool>& done);

void close_fd(int fd);

}  // namespace swarmsweep::protocol
