/*
 * mra ABI 3.0 domain extension "mra.trial_stats/1".
 *
 * A domain that counts work of its own (collision checks, a heuristic's setup time) returns an
 * mra_trial_stats_extension from get_extension(self, MRA_EXTENSION_TRIAL_STATS). The host reads
 * the counters right after the search, before it checks the path, and records them by name in
 * the trial.
 *
 * Extensions version themselves by their id: an incompatible change takes a new id.
 */
#ifndef MRA_ABI_EXT_TRIAL_STATS_H
#define MRA_ABI_EXT_TRIAL_STATS_H

#include "../domain.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_EXTENSION_TRIAL_STATS "mra.trial_stats/1"

typedef struct mra_trial_stats_extension {
  uint32_t struct_size;
  uint32_t stat_count; /* 1..64 */
  /* stat_count names ("collision_checks", "heuristic_setup_s"): lowercase ASCII letters, digits
   * and '_'. Owned by the plugin, valid until destroy. */
  const char* const* stat_names;
  /* Writes stat_count finite values for the current problem, counted since its set_problem,
   * into the caller's `values`. [instance-thread] */
  mra_status (*read)(const mra_domain* self, double* values);
} mra_trial_stats_extension;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_EXT_TRIAL_STATS_H */
