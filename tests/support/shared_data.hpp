// The public benchmark data, which lives beside the repository and is never copied into it. A
// target says where with MRA_SHARED_DATA_DIR; tests that need the data skip when it is absent.
#pragma once

#include <filesystem>
#include <string>

namespace mra::test {

inline std::string shared_data_dir() {
#ifdef MRA_SHARED_DATA_DIR
  return MRA_SHARED_DATA_DIR;
#else
  return "";
#endif
}

// <data>/<folder>/<name>, e.g. shared_data_file("movingai/sc1", "IceFloes.map"), whether or not
// it exists.
inline std::string shared_data_file(const std::string& folder, const std::string& name) {
  return (std::filesystem::path(shared_data_dir()) / folder / name).string();
}

// The same path, or "" when there is no such file.
inline std::string existing_shared_data_file(const std::string& folder, const std::string& name) {
  const std::string path = shared_data_file(folder, name);
  return std::filesystem::exists(path) ? path : std::string();
}

}  // namespace mra::test
