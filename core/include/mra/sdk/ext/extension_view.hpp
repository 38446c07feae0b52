// What the planner-side extension views share (continuous_space_view.hpp and its siblings):
// finding an extension table through the host's adapter, and the error when the domain lacks
// it. Header-only.
#pragma once

#include <mra/sdk/domain_view.hpp>

#include <cstddef>
#include <string>

namespace mra::sdk {

// The adapter's table of extension `id`; throws Error "<who> needs extension <id>, which
// domain 'grid2d' does not provide" when the domain lacks it (the host's adapter names the
// domain in last_error), or when the table is shorter than `min_size`.
inline const void* require_extension(const DomainView& domain, const char* id,
                                     const std::string& who, size_t min_size) {
  const void* table = domain.extension(id);
  if (!table) {
    char text[512];
    text[0] = '\0';
    mra_error error{sizeof(mra_error), {text, sizeof text}, nullptr};
    if (domain.raw()->last_error) domain.raw()->last_error(domain.raw(), &error);
    // "domain 'grid2d' does not provide <id>": the subject is the part before the verb.
    std::string subject = "the domain";
    const std::string said = text, verb = " does not provide " + std::string(id);
    if (said.size() > verb.size() &&
        said.compare(said.size() - verb.size(), verb.size(), verb) == 0)
      subject = said.substr(0, said.size() - verb.size());
    throw Error(who + " needs extension " + id + ", which " + subject + " does not provide",
                nullptr, MRA_ERROR_UNSUPPORTED);
  }
  if (*static_cast<const uint32_t*>(table) < min_size)
    throw Error(who + ": the host's " + id + " table is too small (struct_size " +
                    std::to_string(*static_cast<const uint32_t*>(table)) + ")",
                nullptr, MRA_ERROR_UNSUPPORTED);
  return table;
}

}  // namespace mra::sdk
