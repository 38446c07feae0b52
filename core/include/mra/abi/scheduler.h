/*
 * mra C plugin ABI 3.0: schedulers.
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

#define MRA_SCHEDULER_FACTORY_ID "mra.scheduler_factory/3"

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

/* What stays fixed about one inadmissible queue during a search, passed to reset as an array
 * with stride queues[0].struct_size. The names are the domain's, valid during the reset call. */
typedef struct mra_queue_info {
  uint32_t struct_size;
  uint32_t resolution;         /* the domain resolution whose actions the queue uses */
  uint32_t heuristic;          /* the domain heuristic the queue orders by */
  uint32_t reserved;           /* 0 */
  double weight;               /* w1: the queue's key is g + weight * h */
  const char* resolution_name; /* the domain's name of `resolution` ("7"); never NULL */
  const char* heuristic_name;  /* the domain's name of `heuristic` ("octile"); never NULL */
} mra_queue_info;

/* What stays fixed about the search. */
typedef struct mra_search_info {
  uint32_t struct_size;
  uint32_t queue_count; /* inadmissible queues, >= 1 */
  /* queue_count entries with stride queues[0].struct_size; queue i is MRA* queue i + 1. */
  const mra_queue_info* queues;
  double w2;           /* the anchor test's bound: a queue expands iff min_key <= w2 * anchor */
  const char* variant; /* the MRA* variant ("alg1", "shared_actions", "optimistic") */
} mra_search_info;

typedef struct mra_scheduler mra_scheduler;

/* Every function pointer is required except feedback, which may be NULL. */
struct mra_scheduler {
  uint32_t struct_size;
  void* plugin_data;

  /* Starts a new search over search->queue_count inadmissible queues (indices
   * 0..queue_count-1, which are MRA* queues 1..n), described by `search` (valid during the
   * call). Called before the first choose of every search. [instance-thread] */
  mra_status (*reset)(const mra_scheduler* self, const mra_search_info* search);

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

typedef struct mra_scheduler_factory mra_scheduler_factory;
struct mra_scheduler_factory {
  uint32_t struct_size;
  /* The number of scheduler plugins this factory creates. [any-thread] */
  uint32_t (*count)(const mra_scheduler_factory* factory);
  /* The descriptor of plugin `index` (< count), static for the library's lifetime.
   * [any-thread] */
  const mra_plugin_descriptor* (*get_descriptor)(const mra_scheduler_factory* factory,
                                                 uint32_t index);
  /* Creates a scheduler of the plugin `plugin_id` for one search. A scheduler that draws random
   * numbers draws them only from `seed` (the trial's seed, also host->trial_seed), so a run is
   * reproducible. On failure *out is NULL and *error holds one line and the node at fault; an
   * unknown id is MRA_ERROR_NOT_FOUND. [any-thread] */
  mra_status (*create)(const mra_scheduler_factory* factory, const mra_host* host,
                       const char* plugin_id, const mra_config* config, uint64_t seed,
                       mra_scheduler** out, mra_error* error);
};

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_SCHEDULER_H */
