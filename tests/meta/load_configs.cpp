// load_configs FILE...: reads each file as the host reads it. An experiment (a mapping with
// `planners`) goes through load_experiment, which checks every key and value it knows without
// loading plugins; any other YAML file (a scene, a problem list) must parse. One line per file
// that fails, naming it; exit status 1 if any did.
#include "experiment.hpp"

#include <yaml-cpp/yaml.h>

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  int failed = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string path = argv[i];
    try {
      const YAML::Node root = YAML::LoadFile(path);
      if (root.IsMap() && root["planners"]) mra::host::load_experiment(path);
    } catch (const std::exception& e) {
      std::cout << path << ": " << e.what() << "\n";
      ++failed;
    }
  }
  return failed ? 1 : 0;
}
