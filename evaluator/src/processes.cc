// The job's processes: MPI when built with PUSHGRASP_WITH_MPI and started by a launcher, else one
// process whose collectives are copies.
#include "pushgrasp/evaluator/processes.h"

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "pushgrasp/evaluator/error.h"

#ifndef PUSHGRASP_WITH_MPI
#define PUSHGRASP_WITH_MPI 0
#endif
#if PUSHGRASP_WITH_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace pushgrasp {
namespace {

int process_index = 0, process_count = 1;

#if PUSHGRASP_WITH_MPI
bool mpi_started = false;  // by ProcessGroup
bool mpi_adopted = false;  // started by the program, joined by ProcessGroup: the program finalizes it
MPI_Comm communicator = MPI_COMM_WORLD;  // the group's; the program's own if it gave one

// MPI counts are ints.
int MpiCount(std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(INT_MAX))
    throw std::length_error("a message of " + std::to_string(bytes) + " bytes is too large for MPI");
  return static_cast<int>(bytes);
}
#endif

}  // namespace

ProcessGroup::ProcessGroup([[maybe_unused]] int* argc, [[maybe_unused]] char*** argv) {
#if PUSHGRASP_WITH_MPI
  if (mpi_started) return;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) {  // the program's own MPI: share the work over its world
    MPI_Comm_rank(MPI_COMM_WORLD, &process_index);
    MPI_Comm_size(MPI_COMM_WORLD, &process_count);
    mpi_started = mpi_adopted = true;
    return;
  }
  if (!processes::StartedByLauncher()) return;  // (MPI_Init would start a singleton: ~1 s for nothing)
  int provided = 0;
  // Only the thread that calls the library talks to MPI; the worker threads never do.
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &process_index);
  MPI_Comm_size(MPI_COMM_WORLD, &process_count);
  mpi_started = true;
#endif
}

ProcessGroup::ProcessGroup([[maybe_unused]] int mpi_fortran_communicator) {
#if PUSHGRASP_WITH_MPI
  if (mpi_started) return;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) throw std::logic_error("ProcessGroup(communicator): the program must initialise MPI first");
  communicator = MPI_Comm_f2c(mpi_fortran_communicator);
  MPI_Comm_rank(communicator, &process_index);
  MPI_Comm_size(communicator, &process_count);
  mpi_started = mpi_adopted = true;
#endif
}

ProcessGroup::~ProcessGroup() {
#if PUSHGRASP_WITH_MPI
  if (mpi_started && !mpi_adopted) MPI_Finalize();
  mpi_started = mpi_adopted = false;
  communicator = MPI_COMM_WORLD;
  process_index = 0;
  process_count = 1;
#endif
}

namespace processes {

int Index() { return process_index; }
int Count() { return process_count; }
bool WithMpi() { return PUSHGRASP_WITH_MPI != 0; }

// What the launchers set: Open MPI's mpirun, PMIx (Open MPI; Slurm's srun --mpi=pmix) and PMI (MPICH;
// srun --mpi=pmi2).
bool StartedByLauncher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

void Abort(int exit_code) {
  std::fflush(stdout);
  std::fflush(stderr);
#if PUSHGRASP_WITH_MPI
  if (mpi_started && process_count > 1) MPI_Abort(communicator, exit_code);
  if (mpi_started) MPI_Finalize();  // one process: a plain exit, no abort banner
#endif
  std::exit(exit_code);
}

void AllGatherBytes(const void* mine, std::size_t bytes, void* all) {
#if PUSHGRASP_WITH_MPI
  if (process_count > 1) {
    MPI_Allgather(mine, MpiCount(bytes), MPI_BYTE, all, MpiCount(bytes), MPI_BYTE, communicator);
    return;
  }
#endif
  if (bytes > 0) std::memcpy(all, mine, bytes);
}

void GatherBytesToRoot(const void* mine, std::size_t bytes, void* all) {
#if PUSHGRASP_WITH_MPI
  if (process_count > 1) {
    MPI_Gather(mine, MpiCount(bytes), MPI_BYTE, all, MpiCount(bytes), MPI_BYTE, 0, communicator);
    return;
  }
#endif
  if (bytes > 0) std::memcpy(all, mine, bytes);
}

void BroadcastBytesFromRoot([[maybe_unused]] void* data, [[maybe_unused]] std::size_t bytes) {
#if PUSHGRASP_WITH_MPI
  if (process_count > 1) MPI_Bcast(data, MpiCount(bytes), MPI_BYTE, 0, communicator);
#endif
}

void CheckSameJob(std::uint64_t fingerprint, const char* what) {
  if (BroadcastFromRoot(fingerprint) == fingerprint) return;
  throw InputError(std::string(what) + ": process " + std::to_string(process_index) + " of " +
                   std::to_string(process_count) +
                   " was given a different job than the root process (0); every process must run the "
                   "same command line on the same config and candidate files");
}

}  // namespace processes
}  // namespace pushgrasp
