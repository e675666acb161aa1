// The local lockstep link's sockets: a world and the agents on its machine (and network
// namespace) exchange their steps over Unix sequenced-packet sockets instead of DDS. The world
// listens on an abstract address named after its DDS domain, so parallel runs never meet and
// nothing is left in the file system. A message is one packet; the end of a connection is the
// death of its peer, seen at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace swarmsweep::protocol {

// The abstract socket name of the world of DDS domain `domain` (without the leading NUL).
std::string local_link_name(int domain);

// A listening socket, or -1 (errno says why: EADDRINUSE when another world has this domain).
int listen_local_link(int domain);
// A connected socket to that world, or -1 (no such world in this network namespace).
int connect_local_link(int domain);
// The peer's user id, or -1 if unknown.
long peer_uid(int fd);

// One message; false when the peer is gone or its queue is full.
bool send_packet(int fd, const std::vector<std::uint8_t>& bytes);
// Waits up to timeout_ms (-1 = forever) for one message: its first `size` bytes of `buffer`
// (which is grown once to the largest message). Returns 1 for a message, 0 when the peer closed
// the link, -1 on error or a message too long, -2 on time-out.
int receive_packet(int fd, std::vector<std::uint8_t>& buffer, std::size_t& size, int timeout_ms);

// Ends the link both ways (a thread waiting on it wakes); the fd stays valid until closed.
void shutdown_socket(int fd);
void close_socket(int fd);

}  // namespace swarmsweep::protocol
