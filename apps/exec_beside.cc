#include "exec_beside.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace pushgrasp {

std::string ExecBeside(const std::string& program, std::vector<std::string> argv) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::string path = (self.parent_path() / program).string();
  if (!error) {
    std::vector<char*> words;  // (argv[0] kept: the program the user ran, as records name it)
    for (std::string& word : argv) words.push_back(word.data());
    words.push_back(nullptr);
    std::fflush(nullptr);
    execv(path.c_str(), words.data());  // returns only on failure
  }
  return path + " (installed beside pushgrasp) could not be started: " +
         (error ? error.message() : std::strerror(errno));
}

}  // namespace pushgrasp
