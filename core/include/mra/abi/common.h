/*
 * mra C plugin ABI: common definitions.
 *
 * This header is the normative specification of the ABI shared by the mra host and its plugins.
 * It is plain C11 with no dependencies beyond <stddef.h> and <stdint.h>, and it compiles as C11
 * and as C++17 under -Wall -Wextra -pedantic -Werror (tests/abi checks this).
 *
 * Conventions used throughout the ABI:
 * - Every function returns an mra_status (or a plain value that cannot fail). No C++ exception,
 *   longjmp or abort may cross the boundary.
 * - Ownership: each function says who owns what it takes and returns. Memory is never freed by
 *   the side that did not allocate it. Strings come back in caller-owned buffers with a capacity.
 * - Threads: [any-thread] may be called concurrently from any thread; [instance-thread] may be
 *   called from any thread, but calls on one instance are never concurrent (the host serialises
 *   them); distinct instances may be used concurrently from different threads.
 * - Growable structs start with `uint32_t struct_size`, set by whoever allocates the struct to
 *   sizeof() as it knows it. The reader uses only fields that lie wholly inside struct_size.
 * - Identifiers (plugin ids, extension ids) are ASCII strings. Third parties use reverse-DNS ids
 *   ("com.example.my_domain"); the ids bundled with mra are short names ("grid2d").
 */
#ifndef MRA_ABI_COMMON_H
#define MRA_ABI_COMMON_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Version of this ABI. A host of major M and minor N loads a plugin built against M.k for
 * every k <= N, and refuses any other major or a newer minor, naming both versions. */
#define MRA_ABI_VERSION_MAJOR 1
#define MRA_ABI_VERSION_MINOR 0

typedef int32_t mra_status;
#define MRA_OK 0
#define MRA_ERROR_INVALID_ARGUMENT 1 /* bad config, bad state, bad index */
#define MRA_ERROR_NOT_FOUND 2        /* a file, key, factory or extension does not exist */
#define MRA_ERROR_IO 3               /* a file could not be read or written */
#define MRA_ERROR_BUFFER_TOO_SMALL 4 /* a caller buffer cannot hold the result */
#define MRA_ERROR_UNSUPPORTED 5      /* the operation is not offered by this plugin */
#define MRA_ERROR_INTERNAL 6         /* anything else, including a caught exception */

/* One configuration entry. The host flattens the YAML `config` mapping of a plugin into
 * key/value strings: scalars as written, sequences of scalars as a comma-separated list
 * ("1,7,21"), nested mappings as dotted keys ("upscale.factor"). */
typedef struct mra_config_entry {
  const char* key;
  const char* value;
} mra_config_entry;

/* A read-only configuration handed to a create or load call. Owned by the host and valid only
 * for the duration of that call: copy what you keep. */
typedef struct mra_config {
  uint32_t struct_size;
  uint32_t count;
  const mra_config_entry* entries;
  /* Absolute directory against which relative paths in values are resolved (the directory of
   * the experiment file). Never NULL; may be "". */
  const char* base_dir;
} mra_config;

/* A caller-owned buffer that receives one NUL-terminated error or text message. The callee
 * writes at most `capacity` bytes including the NUL and truncates longer messages. */
typedef struct mra_message_buffer {
  char* data;
  size_t capacity;
} mra_message_buffer;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_COMMON_H */
