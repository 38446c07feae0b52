/*
 * mra C plugin ABI: the plugin entry point.
 *
 * Every plugin shared object exports exactly one symbol, MRA_PLUGIN_ENTRY_SYMBOL, a const
 * mra_plugin_entry. A plugin exports nothing else (link with a version script; see
 * docs/writing-a-domain.md). The host reads abi_major/abi_minor before anything else.
 */
#ifndef MRA_ABI_PLUGIN_H
#define MRA_ABI_PLUGIN_H

#include "common.h"
#include "domain.h"
#include "scheduler.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_PLUGIN_ENTRY_SYMBOL "mra_entry"

#define MRA_PLUGIN_KIND_DOMAIN 1u
#define MRA_PLUGIN_KIND_SCHEDULER 2u

typedef struct mra_plugin_entry {
  uint32_t struct_size;
  uint32_t abi_major; /* MRA_ABI_VERSION_MAJOR the plugin was built against */
  uint32_t abi_minor; /* MRA_ABI_VERSION_MINOR the plugin was built against */
  uint32_t kind;      /* MRA_PLUGIN_KIND_DOMAIN or MRA_PLUGIN_KIND_SCHEDULER */
  const char* id;          /* unique id by which experiments name the plugin */
  const char* version;     /* the plugin's own version, "1.2.0" */
  const char* description; /* one line */
  /* Returns the factory registered under `factory_id` (MRA_DOMAIN_FACTORY_ID or
   * MRA_SCHEDULER_FACTORY_ID), static for the plugin's lifetime, or NULL for an unknown id.
   * [any-thread] */
  const void* (*get_factory)(const char* factory_id);
} mra_plugin_entry;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_PLUGIN_H */
