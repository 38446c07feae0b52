// Command-line options of the benchmarks: "--key value" pairs. --help (or -h) prints the usage and
// exits 0; an unknown key, a key without a value or a value that does not convert is one line on
// stderr naming the key, and exit code 2. Benchmarks are run by hand, so a typo must not start
// an hour of the default run.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>

namespace mra::bench {

// Calls apply(key, value) for each pair; apply returns false for a key it does not know and may
// throw std::invalid_argument or std::out_of_range (std::stoi and friends) for a bad value.
// Returns normally when every option was applied; otherwise exits.
inline void parse_options(
    int argc, char** argv, const char* program, const char* usage,
    const std::function<bool(const std::string&, const std::string&)>& apply) {
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--help" || key == "-h") {
      std::printf("usage: %s %s\n", program, usage);
      std::exit(0);
    }
  }
  for (int i = 1; i < argc; i += 2) {
    const std::string key = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s: %s needs a value (--help lists the options)\n", program,
                   key.c_str());
      std::exit(2);
    }
    const std::string value = argv[i + 1];
    bool known = false;
    try {
      known = apply(key, value);
    } catch (const std::invalid_argument&) {
      std::fprintf(stderr, "%s: %s: '%s' is not a valid value\n", program, key.c_str(),
                   value.c_str());
      std::exit(2);
    } catch (const std::out_of_range&) {
      std::fprintf(stderr, "%s: %s: '%s' is out of range\n", program, key.c_str(), value.c_str());
      std::exit(2);
    }
    if (!known) {
      std::fprintf(stderr, "%s: unknown option %s (--help lists the options)\n", program,
                   key.c_str());
      std::exit(2);
    }
  }
}

}  // namespace mra::bench
