// mra: the host. Loads plugins through the C ABI and runs YAML-described experiments.
#include "campaign.hpp"
#include "experiment.hpp"
#include "process/child.hpp"
#include "report/report.hpp"
#include "runner.hpp"
#include "text.hpp"
#include "validate.hpp"

#include <mra/abi/plugin.h>
#include <mra/loader/plugin_loader.hpp>

#include <boost/program_options.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <thread>

namespace po = boost::program_options;
using mra::host::printable;

namespace {

const char* kUsage =
    "usage: mra <command> [options]\n"
    "commands:\n"
    "  run EXPERIMENT.yaml [--output DIR] [--resume [--retry-failed]] [--jobs N|auto] [--quiet]\n"
    "                                                           run an experiment\n"
    "      [--log-level error|warning|info|debug]               plugin lines shown\n"
    "      [--shard K/N]                                        run one shard of it\n"
    "      [--report]                                           then write its report\n"
    "  merge OUT... --output DIR                                combine shards' output folders\n"
    "  plugins [--verbose]                                      list the plugins found\n"
    "  validate PLUGIN.so [--experiment EXPERIMENT.yaml] [--samples N] [--timeout SECONDS]\n"
    "                                                           check a plugin against the ABI\n"
    "  report DIR... [--output R] [--ompl-log FILE]              tables, plots, OMPL logs\n"
    "  --help | --version\n";

// Lists every plugin found, one line each: a file holding several plugins shows each of them.
// Each file is probed in a child process, so a broken file (one whose constructor aborts, a
// non-ELF file, a wrong ABI, bad descriptors) is listed as broken and the rest still show.
int list_plugins(bool verbose) {
  const std::vector<std::string> dirs = mra::loader::plugin_search_dirs();
  const std::vector<mra::loader::PluginInfo> files = mra::loader::discover_plugins(dirs);
  // Columns as wide as their longest entry: reverse-DNS ids run long.
  size_t id_width = 22, version_width = 10;
  for (const auto& f : files)
    for (const auto& p : f.plugins) {
      id_width = std::max(id_width, printable(p.id).size() + 2);
      version_width = std::max(version_width, printable(p.version).size() + 2);
    }
  const int id_w = int(id_width), version_w = int(version_width);
  std::cout << std::left << std::setw(id_w) << "id" << std::setw(11) << "kind"
            << std::setw(version_w) << "version" << std::setw(6) << "abi"
            << "path\n";
  size_t broken = 0;
  for (const auto& f : files) {
    if (!f.ok()) {
      ++broken;
      std::cout << std::setw(id_w) << "(broken)" << std::setw(11) << "-" << std::setw(version_w)
                << "-" << std::setw(6) << "-" << printable(f.path) << "\n    "
                << printable(f.problem) << "\n";
      continue;
    }
    const std::string abi = std::to_string(f.abi_major) + "." + std::to_string(f.abi_minor);
    for (const auto& p : f.plugins) {
      std::cout << std::setw(id_w) << printable(p.id) << std::setw(11) << p.kind_name()
                << std::setw(version_w) << printable(p.version) << std::setw(6) << abi
                << printable(f.path) << "\n";
      if (!verbose) continue;
      if (!p.description.empty()) std::cout << "    " << printable(p.description) << "\n";
      for (const auto& k : p.params)
        std::cout << "    " << printable(k.key) << " (" << mra::loader::param_kind_name(k.kind)
                  << (k.sweep() ? ", sweeps" : "") << (k.default_value.empty() ? "" : ", default ")
                  << printable(k.default_value) << ")"
                  << (k.description.empty() ? "" : ": " + printable(k.description)) << "\n";
    }
  }
  if (verbose)
    for (const std::string& d : dirs) std::cout << "searched: " << printable(d) << "\n";
  if (broken) std::cerr << "mra: " << broken << " plugin file(s) are broken (listed above)\n";
  return 0;
}

int run(const std::vector<std::string>& args) {
  po::options_description options("run options");
  options.add_options()("output", po::value<std::string>(), "output directory")(
      "resume", "skip trials already recorded in the output directory")(
      "retry-failed", "with --resume: run crashed, out_of_memory and error trials again")(
      "jobs,j", po::value<std::string>(), "trials at once (default 1; auto: one per core)")(
      "shard", po::value<std::string>(), "K/N: run only shard K (0-based) of N")(
      "quiet", "print only the summary")(
      "log-level", po::value<std::string>(),
      "plugin lines shown: error, warning (default), info or debug")(
      "report", "when the campaign ends, write its report (as `mra report OUTPUT`)")(
      "experiment", po::value<std::string>(), "");
  po::positional_options_description positional;
  positional.add("experiment", 1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(options).positional(positional).run(), vm);
  if (!vm.count("experiment")) throw po::error("run: missing EXPERIMENT.yaml");
  mra::host::Experiment experiment;
  {
    // Reading the experiment finds its planner plugins (probing files in children): a signal
    // then ends the run cleanly too.
    mra::host::InterruptGuard interrupts;
    experiment = mra::host::load_experiment(vm["experiment"].as<std::string>());
    if (const int signal = mra::host::InterruptGuard::signal()) {
      std::cerr << "mra: interrupted by " << mra::host::process::signal_name(signal)
                << " while reading the experiment: no trial ran\n";
      return 128 + signal;
    }
  }
  mra::host::RunOptions run_options;
  if (vm.count("output")) run_options.output_dir = vm["output"].as<std::string>();
  run_options.resume = vm.count("resume") > 0;
  run_options.quiet = vm.count("quiet") > 0;
  run_options.retry_failed = vm.count("retry-failed") > 0;
  if (vm.count("log-level")) {
    const std::string level = vm["log-level"].as<std::string>();
    const std::pair<const char*, int32_t> kLevels[] = {{"error", MRA_LOG_ERROR},
                                                       {"warning", MRA_LOG_WARNING},
                                                       {"info", MRA_LOG_INFO},
                                                       {"debug", MRA_LOG_DEBUG}};
    const auto* found = std::find_if(std::begin(kLevels), std::end(kLevels),
                                     [&](const auto& l) { return level == l.first; });
    if (found == std::end(kLevels))
      throw po::error("run: --log-level: expected error, warning, info or debug, got '" +
                      printable(level) + "'");
    run_options.log_level = found->second;
  }
  if (run_options.retry_failed && !run_options.resume)
    throw po::error("run: --retry-failed needs --resume");
  // The shard: --shard K/N, else a Slurm job array's task (its id less the array's first id).
  std::string shard;
  if (vm.count("shard")) {
    shard = vm["shard"].as<std::string>();
  } else if (const char* id = std::getenv("SLURM_ARRAY_TASK_ID")) {
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    if (count) {
      try {
        shard = std::to_string(std::stol(id) - (min ? std::stol(min) : 0)) + "/" + count;
      } catch (const std::exception&) {
        throw po::error("run: SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT are not numbers");
      }
    }
  }
  if (!shard.empty()) {
    unsigned k = 0, n = 0;
    char tail = 0;
    if (std::sscanf(shard.c_str(), "%u/%u%c", &k, &n, &tail) != 2 || n == 0 || k >= n ||
        shard.find('-') != std::string::npos)
      throw po::error("run: --shard: expected K/N with 0 <= K < N, got '" + printable(shard) + "'");
    run_options.shard = k;
    run_options.shards = n;
  }
  if (vm.count("jobs")) {
    const std::string jobs = vm["jobs"].as<std::string>();
    if (jobs == "auto") {
      run_options.jobs = std::max(1u, std::thread::hardware_concurrency());
    } else {
      size_t used = 0;
      long n = 0;
      try {
        n = std::stol(jobs, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != jobs.size() || n < 1 || n > 4096)
        throw po::error("run: --jobs: expected a number from 1 to 4096 or 'auto', got '" +
                        printable(jobs) + "'");
      run_options.jobs = unsigned(n);
    }
  }
  const int code = mra::host::run_experiment(experiment, run_options, std::cout);
  if (!vm.count("report")) return code;
  // The report reads what the campaign wrote; a report that fails does not hide the run's code.
  const std::string output =
      run_options.output_dir.empty() ? experiment.output_dir : run_options.output_dir;
  const int report_code = mra::host::report::report_command({output}, std::cout);
  return code != 0 ? code : report_code;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      std::cout << kUsage;
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version") {
      std::cout << "mra " << MRA_VERSION << " (plugin ABI " << MRA_ABI_VERSION_MAJOR << "."
                << MRA_ABI_VERSION_MINOR << ")\n";
      return 0;
    }
    std::string command = args[0];
    args.erase(args.begin());
    if (command == "run") return run(args);
    if (command == "report") return mra::host::report::report_command(args, std::cout);
    if (command == "merge") {
      po::options_description options("merge options");
      options.add_options()("output", po::value<std::string>(), "the merged output folder")(
          "inputs", po::value<std::vector<std::string>>(), "");
      po::positional_options_description positional;
      positional.add("inputs", -1);
      po::variables_map vm;
      po::store(po::command_line_parser(args).options(options).positional(positional).run(), vm);
      if (!vm.count("inputs")) throw po::error("merge: no output folders given");
      if (!vm.count("output")) throw po::error("merge: missing --output DIR");
      return mra::host::merge_outputs(vm["inputs"].as<std::vector<std::string>>(),
                                      vm["output"].as<std::string>(), std::cout);
    }
    if (command == "validate") return mra::host::validate_command(args, std::cout);
    if (command == "plugins") {
      po::options_description options("plugins options");
      options.add_options()("verbose,v", "show descriptions and searched directories");
      po::variables_map vm;
      po::store(po::command_line_parser(args).options(options).run(), vm);
      return list_plugins(vm.count("verbose") > 0);
    }
    std::cerr << "mra: unknown command '" << command << "'\n" << kUsage;
    return 2;
  } catch (const po::error& e) {
    std::cerr << "mra: " << printable(e.what()) << "\n";
    return 2;
  } catch (const mra::host::InputError& e) {
    std::cerr << "mra: " << printable(e.what()) << "\n";
    return 2;
  } catch (const mra::loader::PluginError& e) {
    std::cerr << "mra: " << printable(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mra: error: " << printable(e.what()) << "\n";
    return 2;
  }
}
