// Checks on the files an arm configuration names (URDF, SRDF, scene, sphere model, meshes),
// made before any parser opens them: a FIFO would block the reader forever, /dev/zero or a
// directory would be reported as a missing file or read without end. Internal.
#pragma once

#include <cstdint>
#include <string>

namespace mra::arm {

// The most an input file may hold: past it the file is refused, not read into memory.
constexpr uint64_t kMaxInputFileBytes = uint64_t(256) << 20;
// A scene or sphere model is YAML: parsed it takes tens of times its size, so less.
constexpr uint64_t kMaxYamlFileBytes = uint64_t(16) << 20;

// Why `path` is no input file ("" when it is a regular file of at most kMaxInputFileBytes):
// "no such file", "is a directory", "is a FIFO, not a regular file", ... Never blocks: the file
// is not opened.
std::string input_file_problem(const std::string& path, uint64_t max_bytes = kMaxInputFileBytes);

// Reads the whole regular file at `path`; throws ModelError(path, what is wrong).
std::string read_input_file(const std::string& path, const std::string& what,
                            uint64_t max_bytes = kMaxInputFileBytes);

}  // namespace mra::arm
