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
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace po = boost::program_options;
using mra::host::printable;

namespace {

// One command's option table: the parser reads it and `mra <command> --help` prints it, so the
// help cannot drift from what is accepted.
struct CommandLine {
  std::string name, synopsis, summary;
  po::options_description visible{"options"};
  po::options_description hidden;  // positional arguments, named in the synopsis instead
  po::positional_options_description positional;
};

std::unique_ptr<CommandLine> make_run() {
  auto c = std::make_unique<CommandLine>();
  c->name = "run";
  c->synopsis = "run EXPERIMENT.yaml [options]";
  c->summary = "run an experiment";
  c->visible.add_options()("output,o", po::value<std::string>()->value_name("DIR"),
                           "output directory (default: the experiment's output_dir)")(
      "resume", "skip trials already recorded in the output directory")(
      "retry-failed", "with --resume: run crashed, out_of_memory and error trials again")(
      "jobs,j", po::value<std::string>()->value_name("N|auto"),
      "trials at once (default 1; auto: one per core)")(
      "shard", po::value<std::string>()->value_name("K/N"),
      "run only shard K (0-based) of N (default: from SLURM_ARRAY_TASK_ID, "
      "SLURM_ARRAY_TASK_COUNT and SLURM_ARRAY_TASK_MIN when set)")("quiet,q",
                                                                   "print only the summary")(
      "log-level", po::value<std::string>()->value_name("LEVEL"),
      "plugin lines shown: error, warning (default), info or debug")(
      "report", "when the campaign ends, write its report (as `mra report OUTPUT`)")(
      "help,h", "show this help");
  c->hidden.add_options()("experiment", po::value<std::string>(), "");
  c->positional.add("experiment", 1);
  return c;
}

std::unique_ptr<CommandLine> make_merge() {
  auto c = std::make_unique<CommandLine>();
  c->name = "merge";
  c->synopsis = "merge OUT... --output DIR";
  c->summary = "combine shards' output folders";
  c->visible.add_options()("output,o", po::value<std::string>()->value_name("DIR"),
                           "the merged output folder")("help,h", "show this help");
  c->hidden.add_options()("inputs", po::value<std::vector<std::string>>(), "");
  c->positional.add("inputs", -1);
  return c;
}

std::unique_ptr<CommandLine> make_report() {
  auto c = std::make_unique<CommandLine>();
  c->name = "report";
  c->synopsis = "report DIR... [options]";
  c->summary = "tables, plots and OMPL logs of output folders";
  c->visible.add_options()("output,o", po::value<std::string>()->value_name("R"),
                           "report folder (default: DIR/report of the first DIR)")(
      "ompl-log", po::value<std::string>()->value_name("FILE"),
      "also write an OMPL benchmark log (one DIR only)")(
      "reference", po::value<std::string>()->value_name("LABEL"),
      "planner the others are compared with")(
      "slice", po::value<std::vector<std::string>>()->value_name("w1=V|w2=V"),
      "the w1 x w2 sweep's slices: time against w2 at w1 = V, or against w1 at w2 = V "
      "(default: the one with most planners)")(
      "formats", po::value<std::string>()->value_name("LIST"),
      "figure formats, comma-separated: png, svg, pdf (default: all three)")(
      "no-plots", "write tables only, no pictures")("help,h", "show this help");
  c->hidden.add_options()("dirs", po::value<std::vector<std::string>>(), "");
  c->positional.add("dirs", -1);
  return c;
}

std::unique_ptr<CommandLine> make_plugins() {
  auto c = std::make_unique<CommandLine>();
  c->name = "plugins";
  c->synopsis = "plugins [options]";
  c->summary = "list the plugins found";
  c->visible.add_options()("verbose,v", "show descriptions, settings and searched directories")(
      "help,h", "show this help");
  return c;
}

std::unique_ptr<CommandLine> make_validate() {
  auto c = std::make_unique<CommandLine>();
  c->name = "validate";
  c->synopsis = "validate PLUGIN.so[#ID] [options]";
  c->summary = "check a plugin against the ABI";
  c->visible.add_options()("experiment", po::value<std::string>()->value_name("EXPERIMENT.yaml"),
                           "also check it on this experiment's problems")(
      "samples", po::value<std::string>()->value_name("N"), "states sampled per check")(
      "timeout", po::value<std::string>()->value_name("SECONDS"), "time allowed per check")(
      "help,h", "show this help");
  c->hidden.add_options()("plugin", po::value<std::string>(), "");
  c->positional.add("plugin", 1);
  return c;
}

const std::vector<std::unique_ptr<CommandLine>>& commands() {
  static const std::vector<std::unique_ptr<CommandLine>> all = [] {
    std::vector<std::unique_ptr<CommandLine>> v;
    v.push_back(make_run());
    v.push_back(make_merge());
    v.push_back(make_report());
    v.push_back(make_plugins());
    v.push_back(make_validate());
    return v;
  }();
  return all;
}

const CommandLine* find_command(const std::string& name) {
  for (const auto& c : commands())
    if (c->name == name) return c.get();
  return nullptr;
}

std::string usage() {
  // One column for every summary, `help`'s too.
  auto row = [](const std::string& synopsis, const std::string& summary) {
    std::string line = "  " + synopsis;
    line += std::string(line.size() < 40 ? 40 - line.size() : 1, ' ');
    return line + summary + "\n";
  };
  std::string text = "usage: mra <command> [options]\ncommands:\n";
  for (const auto& c : commands()) text += row(c->synopsis, c->summary);
  return text + row("help [COMMAND | --man]", "a command's options, or the man page") +
         "  --help | --version\n"
         "`mra <command> --help` lists a command's options.\n";
}

std::string command_help(const CommandLine& c) {
  std::ostringstream out;
  out << "usage: mra " << c.synopsis << "\n" << c.summary << "\n\n" << c.visible;
  return out.str();
}

// Edit distance, to suggest the option a mistyped one was meant to be.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// "; did you mean '--jobs'?" for the visible option nearest to `written`, if one is near.
std::string suggestion(const CommandLine& c, const std::string& written) {
  std::string word = written;
  word.erase(0, word.find_first_not_of('-'));
  word = word.substr(0, word.find('='));
  std::string best;
  size_t best_distance = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& option : c.visible.options()) {
    const std::string name = option->long_name();
    const size_t d = edit_distance(word, name);
    if (d < best_distance || (name.rfind(word, 0) == 0 && !word.empty() && best.empty()))
      best = name, best_distance = std::min(d, best_distance);
  }
  return best.empty() ? "" : "; did you mean '--" + best + "'?";
}

// "; did you mean 'run'?" for the command (or top-level option) nearest to `written`, if one is
// near.
std::string command_suggestion(const std::string& written) {
  std::vector<std::string> names = {"help", "--help", "--version"};
  for (const auto& c : commands()) names.push_back(c->name);
  std::string best;
  size_t best_distance = std::max<size_t>(2, written.size() / 3) + 1;
  for (const std::string& name : names) {
    const size_t d = edit_distance(written, name);
    if (d < best_distance) best = name, best_distance = d;
  }
  return best.empty() ? "" : "; did you mean '" + best + "'?";
}

// Parses `args` with the command's table. Abbreviations are refused: an option is spelled in
// full, as the help shows it.
po::variables_map parse(const CommandLine& c, const std::vector<std::string>& args) {
  po::options_description all;
  all.add(c.visible).add(c.hidden);
  po::variables_map vm;
  try {
    po::store(
        po::command_line_parser(args)
            .options(all)
            .positional(c.positional)
            .style(po::command_line_style::default_style & ~po::command_line_style::allow_guessing)
            .run(),
        vm);
  } catch (const po::unknown_option& e) {
    const std::string written = e.get_option_name();
    throw po::error(c.name + ": unknown option '" + printable(written) + "'" +
                    suggestion(c, written));
  } catch (const po::invalid_command_line_syntax& e) {
    if (e.kind() != po::invalid_command_line_syntax::missing_parameter)
      throw po::error(c.name + ": " + e.what());
    throw po::error(c.name + ": " + e.get_option_name() + ": missing value");
  } catch (const po::too_many_positional_options_error&) {
    throw po::error(c.name + ": too many arguments (usage: mra " + c.synopsis + ")");
  } catch (const po::error& e) {
    throw po::error(c.name + ": " + e.what());
  }
  return vm;
}

// ---- Shell completion and the man page, both read from the option tables ----------------

// The values an option takes, for completion: fixed words, or a kind of path ("" where the
// shell's own file completion fits best).
struct ValueHint {
  const char* option;
  std::vector<std::string> words;
  const char* files;  // "__files__", "__dirs__", "__yaml__" or nullptr
};
const std::vector<ValueHint>& value_hints() {
  static const std::vector<ValueHint> hints = {
      {"log-level", {"error", "warning", "info", "debug"}, nullptr},
      {"jobs", {"auto"}, nullptr},
      {"formats", {"png", "svg", "pdf", "png,svg,pdf"}, nullptr},
      {"slice", {"w1=", "w2="}, nullptr},
      {"output", {}, "__dirs__"},
      {"ompl-log", {}, "__files__"},
      {"experiment", {}, "__yaml__"},
  };
  return hints;
}

// "-o" for an option with a short name, "" for one without.
std::string short_name(const po::option_description& option) {
  const std::string shown =
      option.canonical_display_name(po::command_line_style::allow_dash_for_short);
  return shown.size() == 2 && shown[0] == '-' ? shown : "";
}

// The ids of the plugins found (every kind: domains, schedulers and the planner kinds
// `algorithm:` names), sorted.
std::vector<std::string> plugin_ids() {
  std::set<std::string> ids;
  for (const auto& f : mra::loader::discover_plugins(mra::loader::plugin_search_dirs()))
    for (const auto& p : f.plugins) ids.insert(p.id);
  return {ids.begin(), ids.end()};
}

// `mra __complete WORD...`: the words after `mra` up to the one being completed (the last,
// possibly empty), one candidate per line. A line `__files__`, `__dirs__` or `__yaml__` asks the
// shell to complete paths of that kind itself.
int complete(const std::vector<std::string>& words) {
  const std::string cur = words.empty() ? "" : words.back();
  std::vector<std::string> candidates;
  auto offer = [&](const std::string& word) {
    if (word.compare(0, cur.size(), cur) == 0) candidates.push_back(word);
  };
  const CommandLine* c = words.size() >= 2 ? find_command(words[0]) : nullptr;
  if (words.size() <= 1) {
    for (const auto& command : commands()) offer(command->name);
    for (const char* word : {"help", "--help", "--version"}) offer(word);
  } else if (words[0] == "help") {
    if (words.size() == 2)
      for (const auto& command : commands()) offer(command->name);
  } else if (c) {
    const std::string prev = words[words.size() - 2];
    const po::option_description* takes = nullptr;
    for (const auto& option : c->visible.options())
      if (option->semantic()->max_tokens() > 0 &&
          (prev == "--" + option->long_name() ||
           (!short_name(*option).empty() && prev == short_name(*option))))
        takes = option.get();
    if (takes) {
      for (const ValueHint& hint : value_hints()) {
        if (takes->long_name() != hint.option) continue;
        for (const std::string& word : hint.words) offer(word);
        if (hint.files) candidates.push_back(hint.files);
      }
    } else if (!cur.empty() && cur[0] == '-') {
      for (const auto& option : c->visible.options()) offer("--" + option->long_name());
    } else if (c->name == "run") {
      candidates.push_back("__yaml__");
    } else if (c->name == "validate") {
      for (const std::string& id : plugin_ids()) offer(id);
      candidates.push_back("__files__");
    } else if (c->name == "report" || c->name == "merge") {
      candidates.push_back("__dirs__");
    }
  }
  for (const std::string& word : candidates) std::cout << word << "\n";
  return 0;
}

// `mra completion bash`: the script bash sources (installed as
// share/bash-completion/completions/mra). It asks `mra __complete` for every completion, so it
// follows the option tables and the plugins installed.
std::string bash_completion() {
  return R"(# bash completion for mra; generated by `mra completion bash`. Completions come from
# `mra __complete`, which reads the option tables `mra <command> --help` prints.
_mra() {
  local cur=${COMP_WORDS[COMP_CWORD]} line IFS=$'\n'
  local -a words=("${COMP_WORDS[@]:1:COMP_CWORD}")
  COMPREPLY=()
  for line in $("${COMP_WORDS[0]}" __complete "${words[@]}" 2>/dev/null); do
    case $line in
      __files__) COMPREPLY+=($(compgen -f -- "$cur")) ;;
      __dirs__) COMPREPLY+=($(compgen -d -- "$cur")) ;;
      __yaml__) COMPREPLY+=($(compgen -f -X '!*.@(yaml|yml)' -- "$cur") $(compgen -d -- "$cur")) ;;
      *) COMPREPLY+=("$line") ;;
    esac
  done
  # A path completes to itself: no space after a directory, so its contents come next.
  compopt -o filenames 2>/dev/null
  [[ ${#COMPREPLY[@]} -eq 1 && ${COMPREPLY[0]} == *= ]] && compopt -o nospace 2>/dev/null
  return 0
}
shopt -s extglob
complete -F _mra mra
)";
}

// Text as roff: backslashes and hyphens escaped, no line starting with a control character.
std::string roff(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '\\')
      out += "\\e";
    else if (ch == '-')
      out += "\\-";
    else
      out += ch;
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out.insert(0, "\\&");
  return out;
}

// `mra help --man`: the man page (installed as share/man/man1/mra.1), every command and option
// from the tables `--help` prints.
std::string man_page() {
  std::ostringstream m;
  m << ".TH MRA 1 \"\" \"mra " << MRA_VERSION << "\" \"User Commands\"\n"
    << ".SH NAME\nmra \\- run, merge and report Multi\\-Resolution A* experiments; list and "
       "validate plugins\n"
    << ".SH SYNOPSIS\n.B mra\n.I command\n[\\fIoptions\\fR]\n.br\n.B mra\n"
       "\\fB\\-\\-help\\fR | \\fB\\-\\-version\\fR\n"
    << ".SH DESCRIPTION\n"
    << "mra loads domain, scheduler and planner plugins through its C ABI and runs the "
       "experiments a YAML file describes, one trial per planner and problem, recording each "
       "in the output folder's trials.jsonl.\n"
    << "\\fBmra\\fR \\fIcommand\\fR \\fB\\-\\-help\\fR lists a command's options.\n"
    << ".SH COMMANDS\n";
  for (const auto& c : commands()) {
    m << ".SS \"" << roff("mra " + c->synopsis) << "\"\n" << roff(c->summary) << ".\n";
    for (const auto& option : c->visible.options()) {
      m << ".TP\n";
      if (!short_name(*option).empty()) m << "\\fB" << roff(short_name(*option)) << "\\fR, ";
      const std::string long_name = "--" + option->long_name();
      m << "\\fB" << roff(long_name) << "\\fR";
      if (option->semantic()->max_tokens() > 0)
        m << " \\fI" << roff(option->semantic()->name()) << "\\fR";
      m << "\n" << roff(option->description()) << "\n";
    }
  }
  m << ".SS \"mra help [COMMAND | \\-\\-man]\"\nThe usage, a command's options (as \\fBmra\\fR "
       "\\fIcommand\\fR \\fB\\-\\-help\\fR), or this page.\n"
    << ".SS \"mra completion bash\"\nThe bash completion script (installed as "
       "share/bash\\-completion/completions/mra).\n";
  m << ".SH ENVIRONMENT\n"
    << ".TP\n.B MRA_PLUGIN_PATH\nColon\\-separated directories searched for plugins before "
       "lib/mra/plugins beside the binary.\n"
    << ".TP\n.B SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_MIN\n"
       "Without \\fB\\-\\-shard\\fR, \\fBmra run\\fR runs the shard of this Slurm array task.\n"
    << ".TP\n.B MRA_PYTHON, MRA_REPORT_PLOTS\nThe interpreter and the plotting script "
       "\\fBmra report\\fR uses.\n"
    << ".SH EXIT STATUS\n0 on success; 1 when trials failed (crashed, out of memory, error); 2 "
       "on bad input, with one line naming what is wrong; 128 + N when signal N stopped a run.\n"
    << ".SH SEE ALSO\nThe project's docs/ folder: experiment\\-yaml.md (the experiment file "
       "and the report), scaling\\-out.md (shards and Slurm), writing\\-a\\-planner.md.\n";
  return m.str();
}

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
  const po::variables_map vm = parse(*find_command("run"), args);
  if (!vm.count("experiment")) throw po::error("run: missing EXPERIMENT.yaml");
  mra::host::Experiment experiment;
  {
    // Reading the experiment finds its planner plugins (probing files in children): a signal
    // then ends the run cleanly too.
    mra::host::InterruptGuard interrupts;
    auto interrupted = [] {
      const int signal = mra::host::InterruptGuard::signal();
      std::cerr << "mra: interrupted by " << mra::host::process::signal_name(signal)
                << " while reading the experiment: no trial ran\n";
      return 128 + signal;
    };
    try {
      experiment = mra::host::load_experiment(vm["experiment"].as<std::string>());
    } catch (const std::exception&) {
      // An interrupted probe leaves its plugin unresolved: the interrupt is what to report.
      if (mra::host::InterruptGuard::signal()) return interrupted();
      throw;
    }
    if (mra::host::InterruptGuard::signal()) return interrupted();
  }
  mra::host::RunOptions run_options;
  if (vm.count("output")) run_options.output_dir = vm["output"].as<std::string>();
  if (vm.count("output") && run_options.output_dir.empty())
    throw po::error("run: --output: empty; give the output folder");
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
  // A bad shard is reported as what the user set: the option or the Slurm variables.
  std::string shard, shard_source = "--shard";
  if (vm.count("shard")) {
    shard = vm["shard"].as<std::string>();
  } else if (const char* id = std::getenv("SLURM_ARRAY_TASK_ID")) {
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    if (count) {
      shard_source = std::string("SLURM_ARRAY_TASK_ID=") + id +
                     ", SLURM_ARRAY_TASK_COUNT=" + count +
                     (min ? std::string(", SLURM_ARRAY_TASK_MIN=") + min : "");
      size_t id_used = 0, count_used = 0, min_used = 0;
      long task = -1, first = 0;
      try {
        task = std::stol(id, &id_used);
        std::stol(count, &count_used);
        if (min) first = std::stol(min, &min_used);
      } catch (const std::exception&) {
        id_used = 0;
      }
      if (id_used == 0 || id[id_used] || count[count_used] || (min && min[min_used]) ||
          count_used == 0 || (min && min_used == 0))
        throw po::error("run: " + printable(shard_source) + ": expected whole numbers");
      shard = std::to_string(task - first) + "/" + count;
    }
  }
  if (!shard.empty()) {
    unsigned k = 0, n = 0;
    char tail = 0;
    if (std::sscanf(shard.c_str(), "%u/%u%c", &k, &n, &tail) != 2 || n == 0 || k >= n ||
        shard.find('-') != std::string::npos) {
      if (shard_source == "--shard")
        throw po::error("run: --shard: expected K/N with 0 <= K < N, got '" + printable(shard) +
                        "'");
      throw po::error("run: " + printable(shard_source) + ": gives shard " + printable(shard) +
                      ", expected K/N with 0 <= K < N (K = task id less the array's first id)");
    }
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
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
      (args.empty() ? std::cerr : std::cout) << usage();
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version") {
      std::cout << "mra " << MRA_VERSION << " (commit " << MRA_COMMIT << ", plugin ABI "
                << MRA_ABI_VERSION_MAJOR << "." << MRA_ABI_VERSION_MINOR << ")\n";
      return 0;
    }
    const std::string command = args[0];
    args.erase(args.begin());
    // `help [COMMAND | --man]`, and, not in the usage, what the shell's completion calls.
    if (command == "help") {
      if (args.size() == 1 && args[0] == "--man") {
        std::cout << man_page();
        return 0;
      }
      if (args.empty() || (args.size() == 1 && (args[0] == "--help" || args[0] == "-h"))) {
        std::cout << usage();
        return 0;
      }
      const CommandLine* c = args.size() == 1 ? find_command(args[0]) : nullptr;
      if (!c)
        throw po::error(args.size() == 1 ? "help: unknown command '" + args[0] + "'" +
                                               command_suggestion(args[0])
                                         : "help: too many arguments (usage: mra help [COMMAND "
                                           "| --man])");
      std::cout << command_help(*c);
      return 0;
    }
    if (command == "__complete") return complete(args);
    if (command == "completion") {
      if (args.size() != 1 || args[0] != "bash")
        throw po::error("completion: usage: mra completion bash (the only shell supported)");
      std::cout << bash_completion();
      return 0;
    }
    const CommandLine* line = find_command(command);
    if (!line) {
      std::cerr << "mra: unknown command '" << printable(command) << "'"
                << printable(command_suggestion(command)) << "\n"
                << usage();
      return 2;
    }
    if (std::find_if(args.begin(), args.end(), [](const std::string& a) {
          return a == "--help" || a == "-h";
        }) != args.end()) {
      std::cout << command_help(*line);
      return 0;
    }
    if (command == "run") return run(args);
    const po::variables_map vm = parse(*line, args);
    if (command == "report") {
      if (!vm.count("dirs"))
        throw po::error("report: no output folders given (usage: mra " + line->synopsis + ")");
      // report_command reads the options in their plain spelling.
      std::vector<std::string> forwarded = vm["dirs"].as<std::vector<std::string>>();
      for (const char* key : {"output", "ompl-log", "reference", "formats"})
        if (vm.count(key))
          forwarded.insert(forwarded.end(), {std::string("--") + key, vm[key].as<std::string>()});
      if (vm.count("slice"))
        for (const std::string& slice : vm["slice"].as<std::vector<std::string>>())
          forwarded.insert(forwarded.end(), {"--slice", slice});
      if (vm.count("no-plots")) forwarded.push_back("--no-plots");
      return mra::host::report::report_command(forwarded, std::cout);
    }
    if (command == "merge") {
      if (!vm.count("inputs")) throw po::error("merge: no output folders given");
      if (!vm.count("output")) throw po::error("merge: missing --output DIR");
      if (vm["output"].as<std::string>().empty())
        throw po::error("merge: --output: empty; give the output folder");
      return mra::host::merge_outputs(vm["inputs"].as<std::vector<std::string>>(),
                                      vm["output"].as<std::string>(), std::cout);
    }
    if (command == "validate") {
      std::vector<std::string> forwarded;
      if (vm.count("plugin")) forwarded.push_back(vm["plugin"].as<std::string>());
      for (const char* key : {"experiment", "samples", "timeout"})
        if (vm.count(key))
          forwarded.insert(forwarded.end(), {std::string("--") + key, vm[key].as<std::string>()});
      return mra::host::validate_command(forwarded, std::cout);
    }
    if (command == "plugins") return list_plugins(vm.count("verbose") > 0);
    throw std::logic_error("command '" + command + "' has an option table but no handler");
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
