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

/// A file written in full under a temporary name beside its path, put in place by commit(): a set
/// of files is written first and renamed only once all of them are on disk, so a full disk leaves
/// every previous file as it was. An uncommitted file's temporary is removed on destruction.
class PendingFile {
 public:
  /// Writes the temporary file. @throws std::runtime_error as writeFileAtomically.
  PendingFile(std::string path, const std::string& text);
  ~PendingFile();
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  /// Renames the temporary file over the path. @throws std::runtime_error naming both.
  void commit();

 private:
  std::string path_, tmp_;
};

/// Writes `text` to `path` only where no file of that name exists, in one step (the temporary file
/// is linked to `path`, which fails where one exists), so that of writers racing to create it
/// exactly one succeeds and every reader sees a whole file. Returns false, writing nothing, where
/// `path` exists. @throws std::runtime_error as writeFileAtomically.
bool writeFileIfAbsent(const std::string& path, const std::string& text);

/// A name for a temporary file beside `path` that no other writer uses:
/// `path.tmp.HOST.PID.N` + `suffix` (a suffix keeps an extension that a writer such as FFmpeg
/// reads, e.g. ".mp4").
std::string temporaryPath(const std::string& path, const std::string& suffix = "");

/// Whether `filename` (a name without its directory) has temporaryPath's form.
bool isTemporaryName(const std::string& filename);

/// Removes the temporary files (temporaryPath's names) directly inside `dir`, which writers
/// killed before they committed leave behind; returns how many. Only for a directory that no
/// other process writes to at the time, such as the folder of a run that has ended.
/// @throws std::filesystem::filesystem_error where `dir` cannot be read.
int removeTemporaryFiles(const std::string& dir);

/// The whole content of the file at `path`.
/// @throws std::runtime_error "PATH: cannot open the file: REASON" or "PATH: cannot read the
///         file: REASON", the reason the system's (e.g. "No such file or directory").
std::string readFileText(const std::string& path);

/// Parses the JSON file at `path`, keeping the order of object keys.
/// @throws std::runtime_error as readFileText, and "PATH: not valid JSON: ..." (the parser's
///         position and reason) when it does not parse.
nlohmann::ordered_json readJsonFile(const std::string& path);

}  // namespace ft
