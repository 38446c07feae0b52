// Probes that failed, remembered across processes for a while: one `mra run` resolves in a child
// and again in the campaign process, and every discovery probes every file on the path, so a
// file whose constructor hangs would cost its whole timeout each time.
#pragma once

#include <sys/stat.h>

#include <optional>
#include <string>

namespace mra::loader::probe_cache {

// The unsafe outcome (crash, exit, timeout) remembered for this file, unchanged since, probed
// with this timeout in the same environment (a plugin may behave by its variables) within the
// last ten minutes; the problem text says it was remembered.
std::optional<std::string> find(const std::string& path, const struct stat& st, double timeout);

// Remembers an unsafe outcome; any failure to write is ignored (the cache only saves time).
void remember(const std::string& path, const struct stat& st, double timeout,
              const std::string& problem);

}  // namespace mra::loader::probe_cache
