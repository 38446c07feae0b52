#include "input_file.hpp"

#include "arm_model.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace mra::arm {

std::string input_file_problem(const std::string& path, uint64_t max_bytes) {
  if (path.empty()) return "no file named";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return errno == ENOENT ? "no such file" : std::string("cannot read: ") + std::strerror(errno);
  if (S_ISDIR(st.st_mode)) return "is a directory, not a file";
  if (S_ISFIFO(st.st_mode)) return "is a FIFO, not a regular file";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "is a device, not a regular file";
  if (S_ISSOCK(st.st_mode)) return "is a socket, not a regular file";
  if (!S_ISREG(st.st_mode)) return "is not a regular file";
  if (uint64_t(st.st_size) > max_bytes)
    return "holds " + std::to_string(uint64_t(st.st_size) >> 20) + " MiB, more than the " +
           std::to_string(max_bytes >> 20) + " MiB such a file may hold";
  return "";
}

std::string read_input_file(const std::string& path, const std::string& what, uint64_t max_bytes) {
  const std::string problem = input_file_problem(path, max_bytes);
  if (!problem.empty()) throw ModelError(path, "cannot read the " + what + ": " + problem);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, "cannot read the " + what + ": " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ModelError(path, "cannot read the " + what + ": " + std::strerror(errno));
  return text.str();
}

}  // namespace mra::arm
