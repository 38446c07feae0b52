// Text and file helpers of the grid domains' readers, and the pieces of their one-line messages
// (docs/style.md): `map file 'x.map', line 12: ...`.
#pragma once

#include <cstddef>
#include <fstream>
#include <string>

namespace mra::grid_common {

std::string in_quotes(const std::string& s);
void strip_line_end(std::string& line);
// Without leading and trailing spaces, tabs and carriage returns.
std::string trim(const std::string& s);
// The whole text as one decimal integer without overflow; callers check the range.
bool parse_integer(const std::string& text, long long& value);
// The whole text as one finite number.
bool parse_real(const std::string& text, double& value);

// Opens `path` for reading; throws mra::sdk::Error "cannot open <what> file '<path>'".
std::ifstream open_input(const std::string& path, const char* what);
// "<what> file '<path>', line ": messages about one line append its number and the complaint.
std::string line_prefix(const char* what, const std::string& path);

}  // namespace mra::grid_common
