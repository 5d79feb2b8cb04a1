// pushgrasp's RunServe: runs pushgrasp-serve, the same program with the workbench's HTTP server linked
// in, from the folder this program is in. Linked into every command instead, that server's libraries
// (OpenSSL's start-up above all) would add about 5 ms to the start of each one.
#include <stdexcept>

#include "exec_beside.h"
#include "pushgrasp/evaluator/error.h"
#include "serve_args.h"

namespace pushgrasp {

int RunServe(const ServeArgs&) {
  if (processes::Count() > 1) throw InputError("serve runs as one process, not under mpirun or srun");
  // The same command line (under replay, the replay's): pushgrasp-serve parses it as this one did.
  throw std::runtime_error("serve runs " + ExecBeside("pushgrasp-serve", CurrentRun().argv));
}

}  // namespace pushgrasp
