// A program that runs MPI itself, started by ctest under mpirun -np 2 (test Mpi.EmbeddedProgram):
// without a ProcessGroup every process evaluates alone; with one made after the program's own
// MPI_Init_thread, they share the samples; with one on the program's own communicator, the processes of
// that communicator share them (a split into one communicator per process: each alone again). All give
// the same result bit for bit, and MPI is still the program's to finalize afterwards. Exit 0 if every
// process agrees.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <cstdio>

#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/processes.h"
#include "pushgrasp/evaluator/quality.h"

int main(int argc, char** argv) {
  using namespace pushgrasp;
  int provided = 0, world = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_size(MPI_COMM_WORLD, &world);
  const Part part = MakePart("rectangle", {{0, 0}, {40, 0}, {40, 20}, {0, 20}});
  const Scene scene(part, Gripper{});
  const Grasp grasp{part.centroid, 1.5707963267948966, 30};
  const Uncertainty uncertainty{4, 0.2, 4};
  QualityOptions options;
  options.samples = 200;  // 4 blocks, dealt over the processes
  int failures = 0;
  const QualityResult alone = EvaluateQuality(scene, grasp, uncertainty, options, {.threads = 1});
  failures += alone.processes != 1;
  {
    const ProcessGroup group(&argc, &argv);
    const QualityResult shared = EvaluateQuality(scene, grasp, uncertainty, options, {.threads = 1});
    failures += shared.processes != world;
    failures += shared.outcome_counts != alone.outcome_counts || shared.mean != alone.mean ||
                shared.ci_low != alone.ci_low;
  }
  {
    MPI_Comm own = MPI_COMM_NULL;
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_split(MPI_COMM_WORLD, rank, 0, &own);  // every process its own group of one
    {
      const ProcessGroup group(MPI_Comm_c2f(own));
      const QualityResult split = EvaluateQuality(scene, grasp, uncertainty, options, {.threads = 1});
      failures += split.processes != 1 || processes::Count() != 1;
      failures += split.outcome_counts != alone.outcome_counts || split.mean != alone.mean;
    }
    MPI_Comm_free(&own);
    MPI_Comm copy = MPI_COMM_NULL;
    MPI_Comm_dup(MPI_COMM_WORLD, &copy);
    {
      const ProcessGroup group(MPI_Comm_c2f(copy));
      const QualityResult shared = EvaluateQuality(scene, grasp, uncertainty, options, {.threads = 1});
      failures += shared.processes != world;
      failures += shared.outcome_counts != alone.outcome_counts || shared.mean != alone.mean;
    }
    MPI_Comm_free(&copy);
  }
  int finalized = 0;
  MPI_Finalized(&finalized);
  failures += finalized != 0;
  int all = 0;
  MPI_Allreduce(&failures, &all, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  if (processes::IsRoot())
    std::printf("%d processes: quality %.4f alone and shared; %d failures\n", world, alone.mean, all);
  MPI_Finalize();
  return all == 0 ? 0 : 1;
}
