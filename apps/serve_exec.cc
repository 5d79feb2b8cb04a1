// pushgrasp's RunServe: runs pushgrasp-serve, the same program with the workbench's HTTP server linked
// in, from the folder this program is in. Linked into every command instead, that server's libraries
// (OpenSSL's start-up above all) would add about 5 ms to the start of each one.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushgrasp/evaluator/error.h"
#include "serve_args.h"

namespace pushgrasp {

int RunServe(const ServeArgs&) {
  if (processes::Count() > 1) throw InputError("serve runs as one process, not under mpirun or srun");
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::string server = (self.parent_path() / "pushgrasp-serve").string();
  // The same command line (under replay, the replay's): pushgrasp-serve parses it as this one did.
  std::vector<char*> argv;
  for (std::string& word : CurrentRun().argv) argv.push_back(word.data());
  argv[0] = const_cast<char*>(server.c_str());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  if (!error) execv(server.c_str(), argv.data());  // returns only on failure
  throw std::runtime_error("serve runs " + server + " (installed beside pushgrasp), which could not be started: " +
                           (error ? error.message() : std::strerror(errno)));
}

}  // namespace pushgrasp
