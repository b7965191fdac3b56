#pragma once
// The ranks of a distributed run (DESIGN.md, "Beyond one machine"): the few collective and
// point-to-point operations rwmi needs, behind an interface so that the solver libraries never
// include MPI. world_communicator() is the process's own: MPI_COMM_WORLD in a build with MPI
// (mpi_communicator.cpp), one rank otherwise (serial_world.cpp); CMake picks the file, so no
// solver code asks whether MPI is there.
//
// Reductions are in a fixed order: every rank's value is gathered and summed in rank order, so
// a sum does not depend on MPI's reduction tree and is the same on every rank.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rwmi {

using Bytes = std::vector<std::uint8_t>;

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Sends `send_bytes` bytes to rank `dest` and receives `recv_bytes` bytes from rank `source`
  // (both sides know the sizes), matching on `tag`; a rank of -1 is no partner (nothing
  // sent, or nothing received, on that side).
  virtual void sendrecv(const void* send, std::size_t send_bytes, int dest, void* recv,
                        std::size_t recv_bytes, int source, int tag) = 0;
  // The same without waiting: the buffers must stay untouched until wait_posted(), which
  // completes every exchange posted since the last call.
  virtual void post_sendrecv(const void* send, std::size_t send_bytes, int dest, void* recv,
                             std::size_t recv_bytes, int source, int tag) = 0;
  virtual void wait_posted() = 0;
  // Lets the posted exchanges move on without waiting (MPI_Testall).
  virtual void progress_posted() = 0;
  // Every rank hands one message per rank (to[r] for rank r, possibly empty) and gets back
  // what each rank sent it, indexed by the sender.
  virtual std::vector<Bytes> exchange(const std::vector<Bytes>& to) = 0;
  // Rank `root` gets every rank's bytes by rank (the others get an empty list).
  virtual std::vector<Bytes> gather(const Bytes& mine, int root) = 0;
  // Each value replaced by its sum over the ranks (in rank order) / its maximum, on every rank.
  virtual void sum(double* values, int count) = 0;
  // Integers: an exact sum, the same in any order.
  virtual void sum(std::int64_t* values, int count) = 0;
  virtual void max(double* values, int count) = 0;
  virtual void barrier() = 0;
  // Ends every rank's process with `code` (a failure on one rank must not leave the others
  // waiting in a collective); with one rank, std::exit.
  [[noreturn]] virtual void abort(int code) = 0;
  // What the world is, for logs ("1 rank", "MPI, 4 ranks").
  virtual std::string describe() const = 0;
};

// One rank: every operation is the identity.
class SerialCommunicator final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void sendrecv(const void* send, std::size_t send_bytes, int dest, void* recv,
                std::size_t recv_bytes, int source, int tag) override;
  void post_sendrecv(const void* send, std::size_t send_bytes, int dest, void* recv,
                     std::size_t recv_bytes, int source, int tag) override {
    sendrecv(send, send_bytes, dest, recv, recv_bytes, source, tag);
  }
  void wait_posted() override {}
  void progress_posted() override {}
  std::vector<Bytes> exchange(const std::vector<Bytes>& to) override { return to; }
  std::vector<Bytes> gather(const Bytes& mine, int) override { return {mine}; }
  void sum(double*, int) override {}
  void sum(std::int64_t*, int) override {}
  void max(double*, int) override {}
  void barrier() override {}
  [[noreturn]] void abort(int code) override;
  std::string describe() const override { return "1 rank"; }
};

// The process's communicator, created on first use; in an MPI build started by mpirun (or
// another MPI launcher) MPI_Init runs then and MPI_Finalize at exit. Started without one, it is
// a world of one rank and MPI is never initialised.
Communicator& world_communicator();

}  // namespace rwmi
