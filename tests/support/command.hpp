// A command-line run of a test's binary (the `mra` executable), its output captured in files of
// a test's own directory.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace mra::test {

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CommandRun {
  int code = -1;  // the exit status; -1 when the process did not exit
  std::string out, err;
};

// Runs `binary ARGS...` with no MRA_PLUGIN_PATH and no input; stdout and stderr go through
// `dir`/stdout.txt and `dir`/stderr.txt.
inline CommandRun run_command(const std::string& binary, const std::vector<std::string>& args,
                              const std::filesystem::path& dir) {
  std::string command = "env -u MRA_PLUGIN_PATH '" + binary + "'";
  for (const std::string& a : args) command += " '" + a + "'";
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  command += " </dev/null >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  CommandRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

}  // namespace mra::test
