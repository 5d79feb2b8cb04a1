pushgrasp_add_module(evaluator
  src/geometry.cc
  src/decomposition.cc
  src/part.cc
  src/outcome.cc
  src/force_closure.cc
  src/scenario.cc
  src/pregrasp.cc
  src/simulator.cc
  src/box2d_engine.cc
  src/event_close.cc
  src/event_push.cc
  src/quasi_static.cc
  src/event_engine.cc
  src/simulation_limits.cc
  src/text.cc
  src/sampling.cc
  src/variation.cc
  src/grasp_measures.cc
  src/lift.cc
  src/quality.cc
  src/sweep_grid.cc
  src/push_grasp_runs.cc
  src/processes.cc
)
target_link_libraries(pushgrasp_evaluator
  PUBLIC Eigen3::Eigen
  PRIVATE TBB::tbb box2d::box2d CGAL::CGAL)
target_link_libraries(pushgrasp_evaluator PRIVATE Boost::headers)  # sobol, erfc_inv (sampling.cc)
if(PUSHGRASP_WITH_MPI)  # only processes.cc includes mpi.h
  target_link_libraries(pushgrasp_evaluator PRIVATE MPI::MPI_CXX)
  target_compile_definitions(pushgrasp_evaluator PRIVATE PUSHGRASP_WITH_MPI=1)
endif()
# processes.cc without MPI, for a program that runs one process (apps/: pushgrasp, which under a
# launcher runs pushgrasp-mpi). Its objects come before the library's, whose processes.o is then
# never linked, nor (with --as-needed) MPI's libraries.
add_library(pushgrasp_processes_single OBJECT src/processes.cc)
target_link_libraries(pushgrasp_processes_single PRIVATE pushgrasp_evaluator)
