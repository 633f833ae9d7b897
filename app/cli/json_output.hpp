#pragma once
// The JSON that dartcatch-cli prints (issue 15, item 6): every object is built with
// nlohmann/json, so that a string — a fault reason, a profile or file name — is escaped, never
// pasted between quotes. What the commands share: the key order, the numbers, the line.

#include <iosfwd>
#include <nlohmann/json.hpp>

namespace dartcatch::cli {

/// Keys in the order they are set (the order the commands have always printed them in).
using Json = nlohmann::ordered_json;

/// A number as the commands print it: rounded to `digits` significant digits (printf `%.*g`,
/// the values scripts and docs/benchmarks.md were written against), NaN and ±Inf as null.
[[nodiscard]] Json json_number(double v, int digits = 6);

/// `j` on one line, ended by '\n' and flushed; invalid UTF-8 inside a string (an echoed input
/// line, a file name) is replaced by U+FFFD instead of failing. False if the stream failed.
bool print_json_line(std::ostream& out, const Json& j);

}  // namespace dartcatch::cli
