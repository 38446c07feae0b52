// `mra validate PLUGIN.so`: checks a plugin against the ABI contract, the way a plugin author
// wants to hear about it before a campaign does. Every check runs in a child process of its own,
// so a plugin that crashes, aborts or hangs costs that check a FAIL, never the validator.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace mra::host {

struct ValidateOptions {
  std::string plugin_path;
  std::string experiment_path;    // empty: none (empty configs, no problems)
  uint32_t samples = 200;         // expansions sampled by the random walks of the domain checks
  double timeout_seconds = 10.0;  // per check
};

// Parses the arguments after `validate`; throws InputError (one line) on bad usage.
ValidateOptions parse_validate_args(const std::vector<std::string>& args);

// Runs every check and writes one line per check, then the summary, to `out`. Returns 1 when
// a check failed, else 0. Throws InputError when the plugin or experiment file cannot be used at
// all (missing file, bad YAML): that is bad usage, exit code 2.
int validate_plugin(const ValidateOptions& options, std::ostream& out);

// parse_validate_args + validate_plugin: the `mra validate` command.
int validate_command(const std::vector<std::string>& args, std::ostream& out);

}  // namespace mra::host
