// Text from untrusted sources (input files, plugins) made safe to print and to record.
#pragma once

#include <cstddef>
#include <string>

namespace mra::host {

// The byte offset of the first byte of `text` that does not begin a valid UTF-8 sequence
// (overlong forms, surrogates and code points past U+10FFFF included), or npos.
size_t first_invalid_utf8(const std::string& text);

// `text` as one printable line: control characters (terminal escapes, newlines) and invalid
// UTF-8 bytes become \xNN, and anything past `max_bytes` becomes "...".
std::string printable(const std::string& text, size_t max_bytes = 1000);

// `text` as a JSON string literal, quotes included. Invalid UTF-8 bytes become U+FFFD, so every
// record stays readable by strict parsers whatever a plugin wrote.
std::string json_string(const std::string& text);

// `text` as one CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break,
// its quotes doubled.
std::string csv_field(const std::string& text);

// `text` (a label, a name, a file name) as one line of Markdown text that renders as itself:
// line breaks become spaces (a newline would end a table row), other control characters \xNN
// (an ESC reaches the terminal that shows the file), '<', '>' and '&' HTML entities (a
// `<script>` would run where the Markdown is rendered), and '|', '*' and '`' backslashed ('|'
// would split a cell, '*' or '`' restyle the rest of the line).
std::string markdown_text(const std::string& text);

// `text` as XML character data or an attribute value: '<', '>', '&', quotes as entities, control
// characters as spaces (XML 1.0 allows none but tab and line breaks).
std::string xml_text(const std::string& text);

// A duration for the console with three significant digits whatever its size (not "0.0000 s"):
// "21.4 µs", "2.10 ms", "312 ms", "12.0 s", "4512 s". Negative or not finite: "-".
std::string format_seconds(double seconds);

// Columns in characters, not bytes ("µs" is one character wider than it is long in UTF-8).
size_t display_width(const std::string& text);
std::string pad_left(const std::string& text, size_t width);
std::string pad_right(const std::string& text, size_t width);

}  // namespace mra::host
