#include "solver/common/communicator.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace rwmi {

// With one rank the only partner is itself: a message to itself is copied.
void SerialCommunicator::sendrecv(const void* send, std::size_t send_bytes, int dest, void* recv,
                                  std::size_t recv_bytes, int source, int) {
  if (dest < 0 && source < 0) return;
  if (dest != 0 || source != 0 || send_bytes != recv_bytes)
    throw std::logic_error("SerialCommunicator::sendrecv: only rank 0 exists");
  if (send_bytes > 0) std::memmove(recv, send, send_bytes);
}

void SerialCommunicator::abort(int code) {
  std::exit(code);
}

}  // namespace rwmi
