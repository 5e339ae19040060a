// make_executor for a build without MPI (cmake -DSEDONSET_MPI=OFF, or no libopenmpi-dev).
#include <stdexcept>

#include "study/executor.hpp"

namespace sedonset {

bool mpi_available() { return false; }

ExecutorChoice make_executor(int jobs, const std::atomic<bool>* interrupt) {
  // Every rank would run the whole study on its own and write the same files.
  if (launched_under_mpi())
    throw std::runtime_error(
        "started under mpirun, but this sedonset was built without MPI: install libopenmpi-dev and rebuild "
        "(cmake -DSEDONSET_MPI=ON)");
  return {std::make_unique<LocalExecutor>(jobs, interrupt), true};
}

void finish_mpi() {}

}  // namespace sedonset
