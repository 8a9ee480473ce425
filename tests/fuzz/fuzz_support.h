#pragma once
// What every libFuzzer target of the parsers shares (docs/design.md, "Sanitizer and fuzz
// builds"). A target feeds one input to one reader and checks the reader's contract: a clean
// result, or the project's typed error naming where the input was wrong; never a crash, a hang,
// an exception of another type, or a file written. A broken contract prints why and aborts, which
// libFuzzer reports as a crash and saves the input.
//
// Inputs that a reader takes from a file are written by the target into a private directory
// (made once per process under TMPDIR), and that directory is listed after every input: the
// reader may leave nothing there but the input itself.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <string_view>

namespace ft::fuzz {

/// Ends the process with the contract that broke; libFuzzer keeps the input as a crash.
[[noreturn]] inline void broken(const std::string& contract, const std::string& detail = "") {
  std::fprintf(stderr, "fuzz contract broken: %s%s%s\n", contract.c_str(),
               detail.empty() ? "" : ": ", detail.c_str());
  std::abort();
}

/// `message` must name `where` (a file, "--set", "--vary key=SPEC").
inline void expectNamed(const std::string& message, const std::string& where) {
  if (message.find(where) == std::string::npos) {
    broken("an error that does not name '" + where + "'", message);
  }
}

/// The input as text (it may hold any byte, NUL included).
inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// This process's private directory, made on first use.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") +
                          "/fieldtrack-fuzz-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) broken("cannot make a scratch directory", pattern);
    return std::filesystem::path(pattern);
  }();
  return dir;
}

/// Writes `content` to `path` (inside scratchDir()), replacing what was there.
inline void writeInput(const std::filesystem::path& path, std::string_view content) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  if (!out) broken("cannot write the input file", path.string());
}

/// Every path under `dir`, relative to it. The iterator's paths all begin with `dir` and a
/// separator, so the prefix is cut off as text: std::filesystem::relative would resolve both
/// paths through the file system (a readlink and a stat per component) for every entry of every
/// input.
inline std::set<std::string> listing(const std::filesystem::path& dir) {
  std::set<std::string> paths;
  const std::size_t prefix = dir.string().size() + 1;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    paths.insert(entry.path().string().substr(prefix));
  }
  return paths;
}

/// Aborts when the reader left anything in scratchDir() beyond `expected`.
inline void expectNothingWritten(const std::set<std::string>& expected) {
  const std::set<std::string> found = listing(scratchDir());
  for (const std::string& p : found) {
    if (expected.count(p) == 0) broken("a file written by the reader", p);
  }
}

/// The message of an exception of a type the contract does not allow.
inline std::string unexpected(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return std::string("std::exception: ") + x.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

}  // namespace ft::fuzz
