// The world of a build without MPI: one rank (CMake compiles this file instead of
// mpi_communicator.cpp when MPI is not found or RWMI_MPI is OFF).
#include "solver/common/communicator.hpp"

namespace rwmi {

Communicator& world_communicator() {
  static SerialCommunicator world;
  return world;
}

}  // namespace rwmi
