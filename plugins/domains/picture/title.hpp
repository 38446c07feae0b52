// A picture's title: which planner's search of which problem, and what it did.
#pragma once

#include <mra/abi/ext/render_png.h>

#include <string>

namespace mra::picture {

// "LABEL, problem N: E expansions, path of P states" (or "P points" for a continuous path).
// LABEL is the request's label (ABI 3.2); from an older host, which names the file
// LABEL-problemN.png with a file-safe LABEL, the file's stem stands in for it.
std::string title(const mra_render_request& request);

}  // namespace mra::picture
