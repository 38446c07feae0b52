/*
 * mra C plugin ABI 3.0: the plugin entry point, descriptors and the life cycle of a library.
 *
 * Every plugin shared object exports exactly one symbol, MRA_PLUGIN_ENTRY_SYMBOL, a const
 * mra_plugin_entry. This header declares it with MRA_PLUGIN_EXPORT, so a plugin compiled with
 * hidden visibility (as mra_add_plugin builds them) still exports it; a C author writes
 *
 *   MRA_PLUGIN_EXPORT const mra_plugin_entry mra_entry = { sizeof(mra_plugin_entry), ... };
 *
 * and nothing else needs exporting. The host reads abi_major and the minors before anything
 * else, and never calls into a library whose versions it refused.
 *
 * One library may hold any number of plugins of any kinds (a domain and its scheduler, a family
 * of planners): it offers one factory per kind (MRA_DOMAIN_FACTORY_ID, MRA_SCHEDULER_FACTORY_ID,
 * MRA_PLANNER_FACTORY_ID), and each factory lists its plugins by descriptor and creates
 * instances by plugin id. Plugin ids are unique across all kinds of one library.
 *
 * Life cycle of a library in a process:
 * - The host loads the library and calls init(plugin_path) once, from the thread that loaded
 *   it, before any other function of the library. init may fail: it writes one line to `error`
 *   and returns a status other than MRA_OK; the host then reports the line naming the file,
 *   calls nothing else of the library (not deinit) and unloads it.
 * - After a successful init, get_factory and the factories' count/get_descriptor are
 *   [any-thread]; create is [any-thread]; an instance is [instance-thread].
 * - deinit is called once, from the thread that called init, after the last instance made from
 *   the library was destroyed and before the library is unloaded; never when init failed.
 * - Fork: the host forks worker processes that inherit loaded, initialised libraries and live
 *   instances, and uses them in the child from its single thread; the parent keeps using its
 *   own. So a plugin must not depend, after init, create, load_problems or set_problem, on a
 *   thread it started in them (threads do not survive fork), on a lock another thread could
 *   hold at the fork, or on sharing a file offset or a socket with its twin in another
 *   process. Memory, read-only mappings and descriptors of files it only reads by position
 *   (pread) are safe. A plugin that needs threads starts them lazily, in the process that uses
 *   them, and may call pthread_atfork itself. Probing a file (reading its entry and descriptors)
 *   happens in a short-lived child, after which the parent loads the library afresh.
 */
#ifndef MRA_ABI_PLUGIN_H
#define MRA_ABI_PLUGIN_H

#include "common.h"
#include "domain.h"
#include "planner.h"
#include "scheduler.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Marks the entry symbol as exported whatever the visibility the plugin is compiled with. */
#if defined(_WIN32)
#define MRA_PLUGIN_EXPORT __declspec(dllexport)
#else
#define MRA_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

#define MRA_PLUGIN_ENTRY_SYMBOL "mra_entry"

typedef struct mra_plugin_entry {
  uint32_t struct_size;
  uint32_t abi_major;      /* MRA_ABI_VERSION_MAJOR the library was built against */
  uint32_t abi_minor;      /* MRA_ABI_VERSION_MINOR the library was built against */
  uint32_t min_host_minor; /* the oldest host minor that can serve this library, <= abi_minor */
  /* Called once after the library is loaded and before any other function, with the absolute
   * path of the plugin file (to find data installed beside it); see the life cycle above.
   * May be NULL. */
  mra_status (*init)(const char* plugin_path, mra_message_buffer error);
  /* Called once before the library is unloaded, after every instance was destroyed. May be
   * NULL. */
  void (*deinit)(void);
  /* Returns the factory registered under `factory_id` (MRA_DOMAIN_FACTORY_ID,
   * MRA_SCHEDULER_FACTORY_ID or MRA_PLANNER_FACTORY_ID), static for the library's lifetime, or
   * NULL for a kind the library does not offer. [any-thread] */
  const void* (*get_factory)(const char* factory_id);
} mra_plugin_entry;

MRA_PLUGIN_EXPORT extern const mra_plugin_entry mra_entry;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_PLUGIN_H */
