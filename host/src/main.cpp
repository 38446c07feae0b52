// mra: the host. Loads plugins through the C ABI and runs YAML-described experiments.
#include "experiment.hpp"
#include "runner.hpp"
#include "validate.hpp"

#include <mra/abi/plugin.h>
#include <mra/loader/plugin_loader.hpp>

#include <boost/program_options.hpp>

#include <iomanip>
#include <iostream>

namespace po = boost::program_options;

namespace {

const char* kUsage =
    "usage: mra <command> [options]\n"
    "commands:\n"
    "  run EXPERIMENT.yaml [--output DIR] [--resume] [--quiet]   run an experiment\n"
    "  plugins [--verbose]                                      list the plugins found\n"
    "  validate PLUGIN.so [--experiment EXPERIMENT.yaml] [--samples N] [--timeout SECONDS]\n"
    "                                                           check a plugin against the ABI\n"
    "  --help | --version\n";

int list_plugins(bool verbose) {
  std::vector<std::string> dirs = mra::loader::plugin_search_dirs();
  std::vector<std::string> problems;
  std::vector<mra::loader::Plugin> plugins = mra::loader::discover_plugins(dirs, &problems);
  std::cout << std::left << std::setw(22) << "id" << std::setw(11) << "kind" << std::setw(10)
            << "version" << std::setw(6) << "abi"
            << "path\n";
  for (const auto& p : plugins) {
    std::string abi = std::to_string(p.entry().abi_major) + "." + std::to_string(p.entry().abi_minor);
    std::cout << std::setw(22) << p.id() << std::setw(11) << p.kind_name() << std::setw(10)
              << (p.entry().version ? p.entry().version : "?") << std::setw(6) << abi << p.path()
              << "\n";
    if (verbose && p.entry().description) std::cout << "    " << p.entry().description << "\n";
  }
  for (const std::string& problem : problems) std::cerr << "mra: skipped " << problem << "\n";
  if (verbose)
    for (const std::string& d : dirs) std::cout << "searched: " << d << "\n";
  return 0;
}

int run(const std::vector<std::string>& args) {
  po::options_description options("run options");
  options.add_options()("output", po::value<std::string>(), "output directory")(
      "resume", "skip trials already recorded in the output directory")(
      "quiet", "print only the summary")("experiment", po::value<std::string>(), "");
  po::positional_options_description positional;
  positional.add("experiment", 1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(options).positional(positional).run(), vm);
  if (!vm.count("experiment")) throw po::error("run: missing EXPERIMENT.yaml");
  mra::host::Experiment experiment = mra::host::load_experiment(vm["experiment"].as<std::string>());
  mra::host::RunOptions run_options;
  if (vm.count("output")) run_options.output_dir = vm["output"].as<std::string>();
  run_options.resume = vm.count("resume") > 0;
  run_options.quiet = vm.count("quiet") > 0;
  return mra::host::run_experiment(experiment, run_options, std::cout);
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
    std::cerr << "mra: " << e.what() << "\n";
    return 2;
  } catch (const mra::host::InputError& e) {
    std::cerr << "mra: " << e.what() << "\n";
    return 2;
  } catch (const mra::loader::PluginError& e) {
    std::cerr << "mra: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mra: error: " << e.what() << "\n";
    return 2;
  }
}
