#pragma once
// Whole-file writes that a reader never sees half done, and JSON files read with their name in
// every error.

#include <nlohmann/json.hpp>
#include <string>

namespace ft {

/// Writes `text` to `path` so that a reader sees the old file or the new one, never part of
/// either: the text goes to a temporary file beside `path`, named after the host, the process and
/// a counter (`path.tmp.HOST.PID.N`, so concurrent writers, also batch shards on other machines
/// sharing the directory, never share one), which is written in full, closed and then renamed
/// over `path`.
/// @throws std::runtime_error naming `path` and the reason (the system's, e.g. "No space left on
///         device") when the temporary file cannot be created, written or closed, or the rename
///         fails; the temporary file is removed then and `path` is left as it was.
void writeFileAtomically(const std::string& path, const std::string& text);

/// The whole content of the file at `path`.
/// @throws std::runtime_error "PATH: cannot open the file: REASON" or "PATH: cannot read the
///         file: REASON", the reason the system's (e.g. "No such file or directory").
std::string readFileText(const std::string& path);

/// Parses the JSON file at `path`, keeping the order of object keys.
/// @throws std::runtime_error as readFileText, and "PATH: not valid JSON: ..." (the parser's
///         position and reason) when it does not parse.
nlohmann::ordered_json readJsonFile(const std::string& path);

}  // namespace ft
