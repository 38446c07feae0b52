// Resolving an experiment: every plugin loaded, every planner created, every problem validated,
// so a bad input is reported before any trial runs rather than as the 40th trial's error.
#include "campaign.hpp"
#include "text.hpp"

#include <algorithm>

namespace mra::host {

std::vector<std::pair<std::string, const loader::Plugin*>> ResolvedExperiment::plugins() const {
  std::vector<std::pair<std::string, const loader::Plugin*>> used = {{"domain", &domain->plugin()}};
  for (const auto& planner : planners)
    for (const auto& p : planner->plugins()) used.push_back(p);
  if (schedulers)
    for (const auto& p : schedulers->plugins()) used.push_back(p);
  return used;
}

ResolvedExperiment resolve_experiment(const Experiment& e, std::ostream& log, int32_t log_level,
                                      bool interruptible) {
  ResolvedExperiment r;
  r.experiment = &e;
  r.plugin_dirs = loader::plugin_search_dirs();
  auto at = [](const SourceLocation& where, const std::string& what, const std::exception& ex) {
    return InputError(where.where() + ": " + what + ": " + ex.what());
  };
  // A plugin's refusal, at the line of the node it names (else of its section).
  auto refused = [](const ConfigSource& source, const std::string& what,
                    const loader::PluginError& ex) {
    return InputError(source.where(ex.node()) + ": " + what + ": " + ex.what());
  };
  r.host = std::make_unique<loader::HostServices>(&log, log_level, e.memory_budget);
  r.host->set_trial_seed(e.seed);
  r.schedulers = std::make_unique<loader::SchedulerService>(*r.host, r.plugin_dirs);
  if (interruptible) InterruptGuard::watch(r.host.get());
  try {
    r.domain_plugin = loader::find_plugin(e.domain.plugin, e.base_dir, r.plugin_dirs,
                                          loader::PluginKind::kDomain);
  } catch (const loader::PluginError& ex) {
    throw at(e.domain.location, "domain.plugin", ex);
  }
  try {
    r.domain = std::make_unique<loader::AbiDomain>(r.domain_plugin, *e.domain.config.tree, *r.host);
  } catch (const loader::PluginError& ex) {
    throw refused(e.domain.config, "domain.config", ex);
  }

  if (r.domain->can_post_process()) {
    try {
      r.continuous_space = ContinuousSpace::find(*r.domain);
    } catch (const loader::PluginError& ex) {
      throw refused(e.domain.config, "domain.config", ex);
    }
  }

  const PlannerEnv env{e, *r.domain, *r.host, r.plugin_dirs};
  for (const PlannerConfig& p : e.planners) r.planners.push_back(p.kind->create(p, env));

  uint32_t problem_count = 0;
  try {
    problem_count = r.domain->load_problems(*e.problems.tree);
  } catch (const loader::PluginError& ex) {
    throw refused(e.problems, "problems", ex);
  }
  if (problem_count == 0) throw InputError(e.problems.location.where() + ": problems: none given");
  for (uint32_t i = 0; i < problem_count; ++i) {
    try {
      r.problems.push_back(r.domain->problem(i));
      r.domain->set_problem(i);
      r.start_texts.push_back(r.domain->state_to_text(r.problems.back().start.data()));
    } catch (const loader::PluginError& ex) {
      throw at(e.problems.location, "problem " + std::to_string(i), ex);
    }
  }
  for (uint32_t index : e.pictures.problems)
    if (index >= problem_count)
      throw InputError(e.pictures.location.where() + ": pictures.problems: problem " +
                       std::to_string(index) + " does not exist (there are " +
                       std::to_string(problem_count) + ")");
  r.wants_pictures = !e.pictures.planners.empty() && !e.pictures.problems.empty();
  if (r.wants_pictures && !r.domain->render_extension())
    throw InputError(e.pictures.location.where() + ": pictures: domain '" + r.domain_plugin.id() +
                     "' cannot render pictures");
  return r;
}

}  // namespace mra::host
