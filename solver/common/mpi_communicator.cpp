// The world of a build with MPI: MPI_COMM_WORLD, initialised on first use (thread level
// FUNNELED: only the main thread calls MPI, the OpenMP loops never do) and finalised at exit.
#include <mpi.h>

#include <cstdlib>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "solver/common/communicator.hpp"

namespace rwmi {

namespace {

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string(what) + ": " + std::string(text, length));
}

// Message sizes are ints in MPI: a larger message is refused rather than truncated.
int count_of(std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("MPI message above 2 GiB");
  return static_cast<int>(bytes);
}

class MpiCommunicator final : public Communicator {
 public:
  MpiCommunicator() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;
      check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
      owns_ = true;
    }
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiCommunicator() override {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (owns_ && !finalised) MPI_Finalize();
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void sendrecv(const void* send, std::size_t send_bytes, int dest, void* recv,
                std::size_t recv_bytes, int source, int tag) override {
    // A side without a neighbour (-1) is MPI_PROC_NULL: nothing sent or received there.
    check(MPI_Sendrecv(send, count_of(send_bytes), MPI_BYTE, dest < 0 ? MPI_PROC_NULL : dest, tag,
                       recv, count_of(recv_bytes), MPI_BYTE, source < 0 ? MPI_PROC_NULL : source,
                       tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Sendrecv");
  }

  void post_sendrecv(const void* send, std::size_t send_bytes, int dest, void* recv,
                     std::size_t recv_bytes, int source, int tag) override {
    if (source >= 0) {
      posted_.emplace_back();
      check(MPI_Irecv(recv, count_of(recv_bytes), MPI_BYTE, source, tag, MPI_COMM_WORLD,
                      &posted_.back()),
            "MPI_Irecv");
    }
    if (dest >= 0) {
      posted_.emplace_back();
      // MPI_Isend takes a non-const buffer in MPI 2 signatures; it only reads it.
      check(MPI_Isend(const_cast<void*>(send), count_of(send_bytes), MPI_BYTE, dest, tag,
                      MPI_COMM_WORLD, &posted_.back()),
            "MPI_Isend");
    }
  }

  void wait_posted() override {
    if (posted_.empty()) return;
    check(MPI_Waitall(static_cast<int>(posted_.size()), posted_.data(), MPI_STATUSES_IGNORE),
          "MPI_Waitall");
    posted_.clear();
  }

  void progress_posted() override {
    if (posted_.empty()) return;
    int done = 0;
    check(MPI_Testall(static_cast<int>(posted_.size()), posted_.data(), &done, MPI_STATUSES_IGNORE),
          "MPI_Testall");
  }

  std::vector<Bytes> exchange(const std::vector<Bytes>& to) override {
    std::vector<int> send_counts(size_), recv_counts(size_), send_offsets(size_),
        recv_offsets(size_);
    for (int r = 0; r < size_; ++r) send_counts[r] = count_of(to[r].size());
    check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT,
                       MPI_COMM_WORLD),
          "MPI_Alltoall");
    std::exclusive_scan(send_counts.begin(), send_counts.end(), send_offsets.begin(), 0);
    std::exclusive_scan(recv_counts.begin(), recv_counts.end(), recv_offsets.begin(), 0);
    Bytes send(static_cast<std::size_t>(send_offsets.back()) + send_counts.back());
    for (int r = 0; r < size_; ++r)
      std::copy(to[r].begin(), to[r].end(), send.begin() + send_offsets[r]);
    Bytes recv(static_cast<std::size_t>(recv_offsets.back()) + recv_counts.back());
    check(MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(), MPI_BYTE, recv.data(),
                        recv_counts.data(), recv_offsets.data(), MPI_BYTE, MPI_COMM_WORLD),
          "MPI_Alltoallv");
    std::vector<Bytes> from(size_);
    for (int r = 0; r < size_; ++r)
      from[r].assign(recv.begin() + recv_offsets[r],
                     recv.begin() + recv_offsets[r] + recv_counts[r]);
    return from;
  }

  std::vector<Bytes> gather(const Bytes& mine, int root) override {
    int count = count_of(mine.size());
    std::vector<int> counts(size_), offsets(size_);
    check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, root, MPI_COMM_WORLD),
          "MPI_Gather");
    Bytes all;
    if (rank_ == root) {
      std::exclusive_scan(counts.begin(), counts.end(), offsets.begin(), 0);
      all.resize(static_cast<std::size_t>(offsets.back()) + counts.back());
    }
    check(MPI_Gatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), offsets.data(),
                      MPI_BYTE, root, MPI_COMM_WORLD),
          "MPI_Gatherv");
    std::vector<Bytes> by_rank;
    if (rank_ != root) return by_rank;
    by_rank.resize(size_);
    for (int r = 0; r < size_; ++r)
      by_rank[r].assign(all.begin() + offsets[r], all.begin() + offsets[r] + counts[r]);
    return by_rank;
  }

  // Gathered to every rank and summed in rank order: the same bits on every rank and in every
  // run, whatever MPI's reduction algorithm.
  void sum(double* values, int count) override {
    std::vector<double> all(static_cast<std::size_t>(count) * size_);
    check(MPI_Allgather(values, count, MPI_DOUBLE, all.data(), count, MPI_DOUBLE, MPI_COMM_WORLD),
          "MPI_Allgather");
    for (int k = 0; k < count; ++k) {
      double s = 0.0;
      for (int r = 0; r < size_; ++r) s += all[static_cast<std::size_t>(r) * count + k];
      values[k] = s;
    }
  }

  void sum(std::int64_t* values, int count) override {
    check(MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD),
          "MPI_Allreduce");
  }

  void max(double* values, int count) override {
    check(MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD),
          "MPI_Allreduce");
  }

  void barrier() override { check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier"); }

  [[noreturn]] void abort(int code) override {
    if (size_ == 1) std::exit(code);
    MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);  // MPI_Abort does not return
  }

  std::string describe() const override {
    return "MPI, " + std::to_string(size_) + (size_ == 1 ? " rank" : " ranks");
  }

 private:
  int rank_ = 0, size_ = 1;
  bool owns_ = false;
  std::vector<MPI_Request> posted_;
};

// Whether a launcher (mpirun / mpiexec of Open MPI or MPICH, srun with PMI) started this
// process. Without one, MPI is not initialised at all: a plain `rwmi run` is a world of one rank
// and pays nothing for MPI (Open MPI's singleton start creates session files and shared memory,
// which fails where the file size is limited).
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

}  // namespace

Communicator& world_communicator() {
  if (!launched_by_mpi()) {
    static SerialCommunicator alone;
    return alone;
  }
  static MpiCommunicator world;
  return world;
}

}  // namespace rwmi
