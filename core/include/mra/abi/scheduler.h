/*
 * mra C plugin ABI 2.0: schedulers.
 *
 * A scheduler chooses which inadmissible queue MRA* expands next (ChooseQueue in Alg. 1 of the
 * paper) and learns from feedback after each expansion. The anchor queue is never offered: the
 * search core decides between the chosen queue and the anchor by the w2 test.
 */
#ifndef MRA_ABI_SCHEDULER_H
#define MRA_ABI_SCHEDULER_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_SCHEDULER_FACTORY_ID "mra.scheduler_factory/2"

/* Statistics of one inadmissible queue, passed as an array with stride stats[0].struct_size. */
typedef struct mra_queue_stats {
  uint32_t struct_size;
  uint32_t resolution; /* the domain resolution whose actions the queue uses */
  uint64_t size;       /* states in OPEN; 0 means the queue cannot be chosen */
  uint64_t expansions; /* states expanded from this queue so far in this search */
  double min_key;      /* smallest key in OPEN, +inf when empty */
  double min_h;        /* the queue's h of the state with the smallest key, +inf when empty */
  uint32_t heuristic;  /* the domain heuristic the queue orders by */
  uint32_t reserved;   /* 0 */
  /* w2 * the anchor's smallest key: the queue passes Alg. 1's test iff min_key <= anchor_bound.
   * +inf when the anchor is empty. */
  double anchor_bound;
} mra_queue_stats;

typedef struct mra_scheduler mra_scheduler;

/* Every function pointer is required except feedback, which may be NULL. */
struct mra_scheduler {
  uint32_t struct_size;
  void* plugin_data;

  /* Starts a new search over `queue_count` inadmissible queues (indices 0..queue_count-1,
   * which are MRA* queues 1..n). Called before the first choose of every search.
   * [instance-thread] */
  mra_status (*reset)(const mra_scheduler* self, uint32_t queue_count);

  /* Writes into *chosen the index of a queue with size > 0. `stats` has queue_count entries.
   * The host guarantees that at least one queue is non-empty, and checks the answer.
   * [instance-thread] */
  mra_status (*choose)(const mra_scheduler* self, const mra_queue_stats* stats,
                       uint32_t queue_count, uint32_t* chosen);

  /* Reports the outcome of the last choose, which returned `queue`: a state was expanded from
   * that queue or, when the queue failed the w2 test, from the anchor in its place. `stats` is
   * the state of all queues after that expansion. Called after every choose that led to an
   * expansion: not after the last one, when the search ends there (the goal proven within the
   * bound). May be NULL. [instance-thread] */
  mra_status (*feedback)(const mra_scheduler* self, uint32_t queue, const mra_queue_stats* stats,
                         uint32_t queue_count);

  /* Describes the last failed call on this instance (see mra_domain.last_error).
   * [instance-thread] */
  void (*last_error)(const mra_scheduler* self, mra_error* error);

  /* Releases the instance and everything it owns; `self` is invalid afterwards.
   * [instance-thread] */
  void (*destroy)(const mra_scheduler* self);
};

typedef struct mra_scheduler_factory {
  uint32_t struct_size;
  /* Creates a scheduler for one search. A scheduler that draws random numbers draws them only
   * from `seed` (the trial's seed, also host->trial_seed), so a run is reproducible. On failure
   * *out is NULL and *error holds one line and the node at fault. [any-thread] */
  mra_status (*create)(const mra_host* host, const mra_config* config, uint64_t seed,
                       mra_scheduler** out, mra_error* error);
} mra_scheduler_factory;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_SCHEDULER_H */
