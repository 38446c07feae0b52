/*
 * mra C plugin ABI 3.2: common definitions.
 *
 * This header is the normative specification of the ABI shared by the mra host and its plugins.
 * It is plain C11 with no dependencies beyond <stddef.h> and <stdint.h>, and it compiles as C11
 * and as C++17 under -Wall -Wextra -pedantic -Werror (tests/abi checks this).
 *
 * Conventions used throughout the ABI:
 * - Every function returns an mra_status (or a plain value that cannot fail). No C++ exception,
 *   longjmp or abort may cross the boundary. After a failed call on an instance, the host asks
 *   that instance's last_error for the message the plugin wrote.
 * - Ownership: each function says who owns what it takes and returns. Memory is never freed by
 *   the side that did not allocate it. Strings come back in caller-owned buffers with a capacity.
 * - Threads: [any-thread] may be called concurrently from any thread; [instance-thread] may be
 *   called from any thread, but calls on one instance are never concurrent (the host serialises
 *   them); distinct instances may be used concurrently from different threads.
 * - Growable structs start with `uint32_t struct_size`, set by whoever allocates the struct to
 *   sizeof() as it knows it. The reader uses only fields that lie wholly inside struct_size.
 * - Identifiers (plugin ids, extension ids) are ASCII strings. Third parties use reverse-DNS ids
 *   ("com.example.my_domain"); the ids bundled with mra are short names ("grid2d").
 * - Extension and factory ids end in "/N", their own version: "mra.render_png/1". An
 *   incompatible change takes a new N. A young extension is published as a draft,
 *   "mra.some_ext/1-draft", with its header under abi/draft/: a draft may change in any minor
 *   of the ABI, and a reader matches its id exactly, so a plugin and a host built against
 *   different drafts simply do not see each other's. A draft that settles is republished
 *   without the suffix under abi/ext/ and is frozen from then on.
 *
 * Versions (docs/abi-versions.md): a plugin built against 3.k declares abi_minor = k and
 * min_host_minor = the oldest 3.x host that can serve it (<= k). A host of 3.j loads it when
 * min_host_minor <= j; everything the plugin adds past 3.j lies beyond the struct sizes that host
 * knows and is ignored. Any other major is refused, naming both versions.
 */
#ifndef MRA_ABI_COMMON_H
#define MRA_ABI_COMMON_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_ABI_VERSION_MAJOR 3
#define MRA_ABI_VERSION_MINOR 2

typedef int32_t mra_status;
#define MRA_OK 0
#define MRA_ERROR_INVALID_ARGUMENT 1 /* bad config, bad state, bad index */
#define MRA_ERROR_NOT_FOUND 2        /* a file, key, factory or extension does not exist */
#define MRA_ERROR_IO 3               /* a file could not be read or written */
#define MRA_ERROR_BUFFER_TOO_SMALL 4 /* a caller buffer cannot hold the result */
#define MRA_ERROR_UNSUPPORTED 5      /* the operation is not offered by this plugin */
#define MRA_ERROR_INTERNAL 6         /* anything else, including a caught exception */
#define MRA_ERROR_CANCELLED 7        /* the host's should_stop asked a long call to stop */
#define MRA_ERROR_OUT_OF_MEMORY 8    /* an allocation failed or would exceed the memory budget */

/* ---- Configuration: a read-only tree ---------------------------------------------------------
 * The host hands a plugin its part of the experiment file (YAML) as a tree of nodes. Every node,
 * its strings and its children are owned by the host and valid only for the duration of the call
 * that received the tree: copy what you keep. A plugin that refuses its configuration names the
 * node at fault in mra_error.node, and the host prints that node's file and line. */
#define MRA_CONFIG_NULL 0u     /* `key:` with no value, or `~` */
#define MRA_CONFIG_SCALAR 1u   /* text as written in the file, unquoted */
#define MRA_CONFIG_SEQUENCE 2u /* children are the items, in order */
#define MRA_CONFIG_MAPPING 3u  /* children are the values, in file order; each has a key */

typedef struct mra_config_node mra_config_node;
struct mra_config_node {
  uint32_t struct_size;
  uint32_t kind;      /* MRA_CONFIG_* */
  const char* scalar; /* the text of a scalar; "" for every other kind. Never NULL. */
  const char* key;    /* the key of a mapping's child; NULL for every other node */
  uint32_t child_count;
  const mra_config_node* const* children; /* child_count pointers; NULL when child_count is 0 */
  const char* file;                       /* the file the node was read from; never NULL */
  uint32_t line;                          /* 1-based; 0 when unknown */
  uint32_t column;                        /* 1-based; 0 when unknown */
};

typedef struct mra_config {
  uint32_t struct_size;
  const mra_config_node* root; /* never NULL: a mapping, or a NULL node when nothing was given */
  /* Absolute directory against which relative paths in values are resolved (the directory of
   * the experiment file). Never NULL; may be "". */
  const char* base_dir;
} mra_config;

/* A caller-owned buffer that receives one NUL-terminated text. The callee writes at most
 * `capacity` bytes including the NUL and truncates longer texts. */
typedef struct mra_message_buffer {
  char* data;
  size_t capacity;
} mra_message_buffer;

/* An error as a plugin reports it: one line of text and, when the error is about the
 * configuration, the node at fault (a pointer into the tree of the failed call, or NULL). The
 * message buffer is the caller's; `node` is written by the callee. */
typedef struct mra_error {
  uint32_t struct_size;
  mra_message_buffer message;
  const mra_config_node* node;
} mra_error;

/* ---- Descriptors: what a factory says of each plugin it can create --------------------------
 * A plugin's configuration keys, so the host can list them (`mra plugins --verbose`), refuse a
 * key no plugin takes at its line, record every setting with its default, and sweep the keys
 * that allow it. The plugin still reads and checks its values itself in create. */
#define MRA_PARAM_NUMBER 1u  /* a real number */
#define MRA_PARAM_INTEGER 2u /* an integer */
#define MRA_PARAM_BOOLEAN 3u /* true or false */
#define MRA_PARAM_STRING 4u  /* one scalar: a name, a path, a choice */
#define MRA_PARAM_LIST 5u    /* a sequence of scalars */
#define MRA_PARAM_TREE 6u    /* any node: a mapping or sequence the plugin reads itself */

/* A sequence given for this key sweeps it: the host makes one plugin configuration per value
 * (`w1: [1.5, 2, 3]`). Only for NUMBER, INTEGER, BOOLEAN and STRING keys. */
#define MRA_PARAM_FLAG_SWEEP 1u

typedef struct mra_param_info {
  uint32_t struct_size;
  uint32_t kind;  /* MRA_PARAM_* */
  uint32_t flags; /* MRA_PARAM_FLAG_* */
  uint32_t reserved;
  const char* key;           /* the configuration key */
  const char* default_value; /* its default as YAML text; "" when it has none (or is required) */
  const char* description;   /* one line */
} mra_param_info;

typedef struct mra_plugin_descriptor {
  uint32_t struct_size;
  const char* id;          /* unique id by which experiments name the plugin */
  const char* name;        /* for people: "MRA*", "Grid 2D" */
  const char* version;     /* the plugin's own version, "1.2.0" */
  const char* description; /* one line */
  uint32_t param_count;
  /* param_count pointers; NULL when param_count is 0. A plugin that lists no keys takes
   * whatever it is given (the host passes its mapping through unchecked). */
  const mra_param_info* const* params;
} mra_plugin_descriptor;

/* ---- The host, as a plugin sees it (CLAP-style) -----------------------------------------------
 * Passed to every create call, one per instance: its log lines are named after that instance
 * and the trial that is running. Owned by the host and valid until the instance is destroyed.
 * Every function is [any-thread], never NULL, and never throws or unwinds into the caller. */
#define MRA_LOG_ERROR 0
#define MRA_LOG_WARNING 1
#define MRA_LOG_INFO 2
#define MRA_LOG_DEBUG 3

typedef struct mra_host mra_host;
struct mra_host {
  uint32_t struct_size;
  void* host_data;     /* the host's; plugins never touch it */
  const char* name;    /* "mra" */
  const char* version; /* the host's version, "0.2.0" */
  /* Fixed memory (maps, tables, precomputed heuristics) an instance may allocate, in bytes.
   * A plugin checks its large allocations against it before making them and refuses with
   * MRA_ERROR_OUT_OF_MEMORY and a message naming the key that asked for them. */
  uint64_t memory_budget_bytes;
  /* Writes one line to the host's log at MRA_LOG_* `level`. `message` is the caller's. */
  void (*log)(const mra_host* host, int32_t level, const char* message);
  /* Nonzero when the host wants the current long call (load_problems, a heuristic precompute)
   * to stop: the plugin returns MRA_ERROR_CANCELLED soon after. Cheap: call it often. */
  int32_t (*should_stop)(const mra_host* host);
  /* The seed of the current trial (of the experiment, outside trials). A plugin that draws
   * random numbers draws them only from this seed, so any trial can be rerun alone. */
  uint64_t (*trial_seed)(const mra_host* host);
  /* Returns a host extension registered under `extension_id`, or NULL. */
  const void* (*get_extension)(const mra_host* host, const char* extension_id);
};

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_COMMON_H */
