// Running another of the project's programs, installed beside this one, in this process: `serve`
// runs pushgrasp-serve, and pushgrasp started by an MPI launcher runs pushgrasp-mpi, so that the
// libraries only they need are loaded by them alone.
#pragma once

#include <string>
#include <vector>

namespace pushgrasp {

// Execs `program` from this program's folder with `argv` (its first word kept, the name the user ran):
// the same process, so a launcher's or a terminal's signals still reach it. Returns only on failure,
// with why, naming the path it tried.
std::string ExecBeside(const std::string& program, std::vector<std::string> argv);

}  // namespace pushgrasp
