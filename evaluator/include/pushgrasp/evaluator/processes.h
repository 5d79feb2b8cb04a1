// The processes of one job: MPI ranks when the program was started by an MPI launcher (mpirun, srun)
// and built with PUSHGRASP_WITH_MPI, else one process. The evaluator and the planner split their work
// across them through the few collectives below; nothing else in the project sees MPI.
//
// Every collective must be called by every process, in the same order, with the same sizes, from the
// thread that started MPI (main's; never from inside a parallel loop): the library calls them inside
// EvaluateQuality(Grid) and Rank, so every process must make the same library calls, one at a time,
// with the same inputs (the command line and config are the same everywhere). A decision that depends
// on anything else, such as the clock, must be taken on the root and shared (BroadcastFromRoot).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace pushgrasp {

// The library never starts MPI by itself: without a ProcessGroup every call runs as one process, even
// in a program that runs MPI for its own purposes. A ProcessGroup opts in: if the program already
// initialised MPI (with at least MPI_THREAD_FUNNELED), the work is shared over MPI_COMM_WORLD and MPI
// is left for the program to finalize; else it starts MPI if an MPI launcher started this process
// (else nothing: a plain run pays no MPI start-up) and finalizes it when destroyed. At most one at a
// time, made and destroyed on the thread that calls the library.
class ProcessGroup {
 public:
  ProcessGroup(int* argc, char*** argv);
  // The work shared over the program's own communicator instead of MPI_COMM_WORLD (a sub-group of its
  // processes, say), given as its Fortran handle, MPI_Comm_c2f(comm), so that this header needs no
  // MPI. MPI must already be initialised by the program, which finalizes it. Without MPI support one process.
  explicit ProcessGroup(int mpi_fortran_communicator);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;
};

namespace processes {

int Index();  // 0-based, 0 is the root
int Count();  // >= 1
inline bool IsRoot() { return Index() == 0; }
// Whether this build shares work over MPI (PUSHGRASP_WITH_MPI), and whether an MPI launcher (mpirun,
// srun) started this process.
bool WithMpi();
bool StartedByLauncher();

// Ends every process of the job with `exit_code` (MPI_Abort); with one process, std::exit. For error
// paths: the other processes may be waiting in a collective and would otherwise wait forever.
[[noreturn]] void Abort(int exit_code);

// `bytes` bytes from every process into `all` (Count()·bytes), in process order, on every process.
void AllGatherBytes(const void* mine, std::size_t bytes, void* all);
// The same, received on the root only (`all` is not touched elsewhere and may be null).
void GatherBytesToRoot(const void* mine, std::size_t bytes, void* all);
// The root's `bytes` bytes at `data` copied to every other process.
void BroadcastBytesFromRoot(void* data, std::size_t bytes);

// Typed forms for plain data. Every process passes the same `mine.size()`.
template <typename T>
std::vector<T> AllGather(const std::vector<T>& mine) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::vector<T> all(mine.size() * static_cast<std::size_t>(Count()));
  AllGatherBytes(mine.data(), mine.size() * sizeof(T), all.data());
  return all;
}
// Empty on every process but the root.
template <typename T>
std::vector<T> GatherToRoot(const std::vector<T>& mine) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::vector<T> all(IsRoot() ? mine.size() * static_cast<std::size_t>(Count()) : 0);
  GatherBytesToRoot(mine.data(), mine.size() * sizeof(T), all.data());
  return all;
}
template <typename T>
T BroadcastFromRoot(T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  BroadcastBytesFromRoot(&value, sizeof value);
  return value;
}

// Combines a number into a running fingerprint (FNV-1a over its bytes), for checking that every
// process was given the same job. Numbers only: a struct's padding bytes are not defined.
template <typename T>
std::uint64_t Fingerprint(std::uint64_t hash, T value) {
  static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>);
  const auto* bytes = reinterpret_cast<const unsigned char*>(&value);
  for (std::size_t i = 0; i < sizeof value; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ULL;
  return hash;
}
inline constexpr std::uint64_t kFingerprintStart = 0xcbf29ce484222325ULL;

// Throws InputError on every process whose fingerprint differs from the root's: they were given a
// different job (another config file on that node, say), and mixing their results would be wrong.
// `what` names the job in the message ("evaluate", "rank").
void CheckSameJob(std::uint64_t fingerprint, const char* what);

}  // namespace processes
}  // namespace pushgrasp
