// Scenario values, their parsing from text and YAML, and their resolved YAML, JSON and table forms.
// Every rule about a key comes from the registry in scenario_keys.cc.

#include "experiments/scenario.h"

#include "engine/component_registry.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <system_error>
#include <unordered_map>

namespace ft {
namespace {

namespace fs = std::filesystem;

// The same type as Scenario::Value (a private name there).
using Value = std::variant<bool, long long, double, std::string>;

constexpr std::size_t kSuggestionsMax = 3;
constexpr std::size_t kCommentColumnMax = 40;  // wider values do not push every comment right

std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// Keys whose values are free text, written quoted.
bool isText(KeyType t) { return t == KeyType::kString || t == KeyType::kPath; }

const char* typeName(KeyType t) {
  switch (t) {
    case KeyType::kBool:
      return "bool";
    case KeyType::kInt:
      return "int";
    case KeyType::kDouble:
      return "number";
    case KeyType::kString:
      return "string";
    case KeyType::kPath:
      return "path";
    case KeyType::kEnum:
      return "enum";
  }
  return "unknown";
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

std::vector<std::string> splitDots(const std::string& name) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (std::size_t dot; (dot = name.find('.', begin)) != std::string::npos; begin = dot + 1) {
    parts.push_back(name.substr(begin, dot - begin));
  }
  parts.push_back(name.substr(begin));
  return parts;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// ---- Suggestions -------------------------------------------------------------------------------

/// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of
/// neighbours each cost 1 (a swapped pair is the commonest typo) — exact up to `bound`, and
/// bound + 1 for any larger distance. Only the band |i - j| <= bound of the table can hold a
/// distance within the bound, and a row whose band is all beyond it ends the search, so a
/// candidate costs O(length x bound) rather than O(length^2): an unknown key is compared with
/// every key of the registry. `rows` is three rows of scratch, reused across candidates.
std::size_t editDistance(const std::string& a, const std::string& b, std::size_t bound,
                         std::vector<std::size_t> (&rows)[3]) {
  const std::size_t n = a.size(), m = b.size();
  const std::size_t beyond = bound + 1;
  if ((n > m ? n - m : m - n) > bound) return beyond;
  for (std::vector<std::size_t>& r : rows) r.assign(m + 1, beyond);
  // rows[i % 3] is row i of the table; entries outside the band stay `beyond`.
  for (std::size_t j = 0; j <= std::min(m, bound); ++j) rows[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    std::vector<std::size_t>& d = rows[i % 3];
    const std::vector<std::size_t>& up = rows[(i + 2) % 3];
    const std::vector<std::size_t>& up2 = rows[(i + 1) % 3];
    const std::size_t lo = i > bound ? i - bound : 0;
    const std::size_t hi = std::min(m, i + bound);
    if (lo > 0) d[lo - 1] = beyond;
    std::size_t row_min = beyond;
    for (std::size_t j = lo; j <= hi; ++j) {
      std::size_t v;
      if (j == 0) {
        v = i;
      } else {
        const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
        v = std::min({up[j] + 1, d[j - 1] + 1, up[j - 1] + cost});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
          v = std::min(v, up2[j - 2] + 1);
        }
      }
      d[j] = std::min(v, beyond);
      row_min = std::min(row_min, d[j]);
    }
    if (hi < m) d[hi + 1] = beyond;
    if (row_min > bound) return beyond;
  }
  return rows[n % 3][m];
}

std::string lastSegment(const std::string& name) { return splitDots(name).back(); }

/// The candidates nearest to `word` within a distance that grows with its length; failing that
/// (when `match_last_segment`), those whose last dotted segment equals `word`'s ("horizon" for
/// "nmpc.horizon").
std::vector<std::string> closest(const std::string& word,
                                 const std::vector<std::string>& candidates,
                                 bool match_last_segment) {
  const std::size_t allowed = std::max<std::size_t>(1, std::min<std::size_t>(3, word.size() / 4));
  std::size_t best = allowed + 1;
  std::vector<std::string> out;
  std::vector<std::size_t> rows[3];
  for (const std::string& c : candidates) {
    const std::size_t d = editDistance(word, c, allowed, rows);
    if (d > allowed) continue;
    if (d < best) {
      best = d;
      out.clear();
    }
    if (d == best && out.size() < kSuggestionsMax) out.push_back(c);
  }
  if (out.empty() && match_last_segment) {
    const std::string last = lastSegment(word);
    for (const std::string& c : candidates) {
      if (lastSegment(c) == last && out.size() < kSuggestionsMax) out.push_back(c);
    }
  }
  return out;
}

/// "; did you mean 'a'?", "; did you mean 'a' or 'b'?", or "" without suggestions.
std::string didYouMean(const std::vector<std::string>& suggestions) {
  if (suggestions.empty()) return "";
  std::string out = "; did you mean ";
  for (std::size_t i = 0; i < suggestions.size(); ++i) {
    if (i) out += i + 1 == suggestions.size() ? " or " : ", ";
    out += quoted(suggestions[i]);
  }
  return out + "?";
}

// ---- The registry, indexed and checked ---------------------------------------------------------

std::string rangeText(const KeySpec& k) {
  const bool low = std::isfinite(k.min), high = std::isfinite(k.max);
  if (low && high) {
    return std::string(k.min_open ? "(" : "[") + formatDoubleExact(k.min) + ", " +
           formatDoubleExact(k.max) + (k.max_open ? ")" : "]");
  }
  if (low) return std::string(k.min_open ? "> " : ">= ") + formatDoubleExact(k.min);
  if (high) return std::string(k.max_open ? "< " : "<= ") + formatDoubleExact(k.max);
  return "any";
}

/// What a key accepts, as the object of "expects": "a number in (0, 0.2] (s)".
std::string expectation(const KeySpec& k, bool with_range) {
  std::string s;
  switch (k.type) {
    case KeyType::kBool:
      return "true or false";
    case KeyType::kEnum:
      return "one of " + join(k.choices, "|");
    case KeyType::kString:
      return "a string";
    case KeyType::kPath:
      return "a file name";
    case KeyType::kInt:
      s = "an integer";
      break;
    case KeyType::kDouble:
      s = "a number";
      break;
  }
  if (with_range) {
    const bool bounded = std::isfinite(k.min) && std::isfinite(k.max);
    s += (bounded ? " in " : " ") + rangeText(k);
  }
  if (!k.unit.empty()) s += " (" + k.unit + ")";
  return s;
}

std::string valueText(const Value& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const long long* i = std::get_if<long long>(&v)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&v)) return formatDoubleExact(*d);
  return std::get<std::string>(v);
}

bool inRange(const KeySpec& k, double v) {
  if (v < k.min || (k.min_open && v == k.min)) return false;
  if (v > k.max || (k.max_open && v == k.max)) return false;
  return true;
}

/// Digits of a number as from_chars reads them: one leading '+' dropped (from_chars takes '-'
/// only).
std::string_view numberBody(const std::string& text) {
  std::string_view s(text);
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  return s;
}

[[noreturn]] void throwExpects(const KeySpec& k, const std::string& where, bool with_range,
                               const std::string& found, const std::string& tail = "") {
  throw ScenarioError(where, k.name,
                      "key " + quoted(k.name) + " expects " + expectation(k, with_range) +
                          ", found " + found + tail);
}

/// What follows an unknown choice: the nearest choices, or, for the keys that select a component,
/// where a component from a plug-in comes from.
std::string enumTail(const KeySpec& k, const std::string& text) {
  const std::string near = didYouMean(closest(text, k.choices, false));
  const bool selects_component = k.name == "plant" || k.name == "estimator" ||
                                 k.name == "controller" || k.name == "reference.kind";
  if (!near.empty() || !selects_component) return near;
  return " (a plug-in's component needs --plugin FILE)";
}

/// The value of `text` for key `k`; relative kPath names resolve against `base_dir`.
Value parseValue(const KeySpec& k, const std::string& text, const std::string& where,
                 const std::string& base_dir) {
  switch (k.type) {
    case KeyType::kBool:
      if (text == "true") return true;
      if (text == "false") return false;
      throwExpects(k, where, false, quoted(text));
    case KeyType::kInt: {
      const std::string_view s = numberBody(text);
      long long v = 0;
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec == std::errc::result_out_of_range) throwExpects(k, where, true, quoted(text));
      if (ec != std::errc() || end != s.data() + s.size()) {
        throwExpects(k, where, false, quoted(text));
      }
      if (!inRange(k, static_cast<double>(v))) throwExpects(k, where, true, quoted(text));
      return v;
    }
    case KeyType::kDouble: {
      const std::string_view s = numberBody(text);
      double v = 0.0;
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec == std::errc::result_out_of_range) throwExpects(k, where, true, quoted(text));
      if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
        throwExpects(k, where, false, quoted(text));
      }
      if (!inRange(k, v)) throwExpects(k, where, true, quoted(text));
      return v;
    }
    case KeyType::kString:
      return text;
    case KeyType::kPath: {
      if (text.empty()) return text;
      fs::path p(text);
      std::error_code ec;
      if (p.is_relative()) p = base_dir.empty() ? fs::absolute(p, ec) : fs::path(base_dir) / p;
      p = p.lexically_normal();
      if (ec || !fs::is_regular_file(p, ec)) {
        const std::string looked =
            p.string() == text ? "" : " (looked for " + quoted(p.string()) + ")";
        throw ScenarioError(
            where, k.name,
            "key " + quoted(k.name) + " expects an existing file, found " + quoted(text) + looked);
      }
      return p.string();
    }
    case KeyType::kEnum:
      if (std::find(k.choices.begin(), k.choices.end(), text) != k.choices.end()) return text;
      throwExpects(k, where, false, quoted(text), enumTail(k, text));
  }
  throw std::logic_error("parseValue: unhandled key type");
}

struct Registry {
  std::vector<KeySpec> keys;
  std::uint64_t generation = 0;  ///< componentGeneration() it was built at
  std::unordered_map<std::string, std::size_t> index;
  std::map<std::string, std::string> sections;  ///< section name -> its first key
  std::vector<std::string> names;
  std::vector<Value> defaults;
  std::size_t max_depth = 0;  ///< dotted segments of the deepest key
};

[[noreturn]] void registryBroken(const std::string& name, const std::string& why) {
  throw std::logic_error("scenario registry: key '" + name + "' " + why);
}

void checkName(const KeySpec& k) {
  const std::vector<std::string> parts = splitDots(k.name);
  for (const std::string& part : parts) {
    const bool ok = !part.empty() && std::all_of(part.begin(), part.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
    if (!ok) registryBroken(k.name, "is not made of dotted [a-z0-9_]+ segments");
  }
  if (k.name == "preset") registryBroken(k.name, "is reserved for a file's preset");
  const bool deg = endsWith(k.name, "_deg"), degps = endsWith(k.name, "_degps");
  if (deg != (k.unit == "deg") || degps != (k.unit == "deg/s") ||
      (!deg && !degps && k.unit.find("deg") != std::string::npos)) {
    registryBroken(k.name, "breaks the rule: degrees only in _deg (deg) and _degps (deg/s) keys");
  }
}

void checkSpec(const KeySpec& k) {
  checkName(k);
  if (k.doc.empty() || k.doc.find('\n') != std::string::npos) {
    registryBroken(k.name, "needs a one-line doc");
  }
  if ((k.type == KeyType::kEnum) == k.choices.empty()) {
    registryBroken(k.name, "must have choices exactly when it is an enum");
  }
  const bool numeric = k.type == KeyType::kInt || k.type == KeyType::kDouble;
  if (numeric && !(k.min <= k.max)) registryBroken(k.name, "has an empty range");
  if (k.type == KeyType::kPath && !k.default_value.empty()) {
    registryBroken(k.name, "is a path and must default to \"\"");
  }
}

Registry buildRegistry() {
  Registry r;
  r.keys = buildScenarioKeys();
  const std::vector<KeySpec>& keys = r.keys;
  std::vector<std::string> open;  // sections of the previous key
  std::map<std::string, bool> closed;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const KeySpec& k = keys[i];
    checkSpec(k);
    if (!r.index.emplace(k.name, i).second) registryBroken(k.name, "is listed twice");
    r.names.push_back(k.name);
    // Sections must be contiguous, so the nested YAML writes each one once.
    const std::vector<std::string> parts = splitDots(k.name);
    r.max_depth = std::max(r.max_depth, parts.size());
    std::vector<std::string> sections;
    for (std::size_t s = 0; s + 1 < parts.size(); ++s) {
      sections.push_back(s ? sections.back() + "." + parts[s] : parts[s]);
    }
    for (const std::string& o : open) {
      if (std::find(sections.begin(), sections.end(), o) == sections.end()) closed[o] = true;
    }
    for (const std::string& s : sections) {
      if (closed.count(s)) registryBroken(k.name, "reopens section '" + s + "'; group it");
      r.sections.emplace(s, k.name);
    }
    open = sections;
    try {
      r.defaults.push_back(parseValue(k, k.default_value, "default", ""));
    } catch (const ScenarioError& e) {
      registryBroken(k.name, std::string("has an invalid default: ") + e.what());
    }
    if (valueText(r.defaults.back()) != k.default_value) {
      registryBroken(k.name, "has a default that is not in canonical form");
    }
  }
  for (const KeySpec& k : keys) {
    if (r.sections.count(k.name)) registryBroken(k.name, "is both a key and a section");
  }
  return r;
}

/// The registry, rebuilt when a component was registered since it was built (a plug-in).
const Registry& registry() {
  static std::unique_ptr<Registry> r;
  if (!r || r->generation != componentGeneration()) {
    auto fresh = std::make_unique<Registry>(buildRegistry());
    // Read after building: the first build registers the built-in components.
    fresh->generation = componentGeneration();
    r = std::move(fresh);
  }
  return *r;
}

std::optional<std::size_t> keyIndex(const std::string& name) {
  const Registry& r = registry();
  const auto it = r.index.find(name);
  if (it == r.index.end()) return std::nullopt;
  return it->second;
}

/// The error for a name that is not a key: a section, or unknown (with suggestions).
[[noreturn]] void throwNotAKey(const std::string& name, const std::string& where,
                               const std::string& found) {
  const Registry& r = registry();
  const auto section = r.sections.find(name);
  if (section != r.sections.end()) {
    throw ScenarioError(where, name,
                        quoted(name) + " is a section of keys (e.g. " + quoted(section->second) +
                            "), not a key; found " + found);
  }
  const std::vector<std::string> near = closest(name, r.names, true);
  throw ScenarioError(
      where, name,
      "unknown key " + quoted(name) +
          (near.empty() ? " ('fieldtrack keys' lists every key)" : didYouMean(near)));
}

// ---- YAML files --------------------------------------------------------------------------------

std::string at(const std::string& file, const YAML::Mark& m) {
  if (m.is_null()) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string nodeKind(const YAML::Node& n) {
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a sequence";
  if (n.IsScalar()) return quoted(n.Scalar());
  return "nothing";
}

struct Assignment {
  std::size_t index;
  std::string text;
  std::string where;
};

/// What a scenario file asks for, before anything is applied.
struct FileRequest {
  std::optional<std::string> preset;
  std::string preset_where;
  std::vector<Assignment> assignments;
};

class YamlCollector {
 public:
  explicit YamlCollector(std::string file) : file_(std::move(file)) {}

  FileRequest collect(const YAML::Node& root) {
    if (root.IsNull()) return {};
    if (!root.IsMap()) {
      throw ScenarioError(at(file_, root.Mark()), "",
                          "expected a map of scenario keys, found " + nodeKind(root));
    }
    FileRequest request;
    walk(root, "", request);
    return request;
  }

 private:
  void walk(const YAML::Node& map, const std::string& prefix, FileRequest& request) {
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node key = it->first;  // copies: operator-> yields a temporary
      const YAML::Node value = it->second;
      const std::string key_at = at(file_, key.Mark());
      if (!key.IsScalar()) {
        throw ScenarioError(key_at, prefix, "expected a key name, found " + nodeKind(key));
      }
      const std::string name = prefix.empty() ? key.Scalar() : prefix + "." + key.Scalar();
      const auto [first, fresh] = seen_.emplace(name, key_at);
      if (!fresh) {
        throw ScenarioError(key_at, name,
                            quoted(name) + " is given twice (first at " + first->second + ")");
      }
      const std::string value_at = value.IsNull() ? key_at : at(file_, value.Mark());
      if (name == "preset") {
        if (!value.IsScalar()) {
          throw ScenarioError(value_at, name,
                              "'preset' expects a preset name, found " + nodeKind(value));
        }
        request.preset = value.Scalar();
        request.preset_where = value_at;
        continue;
      }
      if (const std::optional<std::size_t> index = keyIndex(name)) {
        const KeySpec& spec = scenarioKeys()[*index];
        const bool empty_text = value.IsNull() && isText(spec.type);
        if (!value.IsScalar() && !empty_text) throwExpects(spec, value_at, false, nodeKind(value));
        request.assignments.push_back({*index, empty_text ? "" : value.Scalar(), value_at});
        continue;
      }
      const bool section = registry().sections.count(name) > 0;
      // A map under a name that is no section is walked on to name the unknown key at its leaf
      // (with the nearest key's suggestion), but never below the deepest key: an alias of a map
      // inside itself (`a: &x {b: *x}`) is a cycle that would recurse for good.
      const bool deeper_than_any_key = splitDots(name).size() >= registry().max_depth;
      if (value.IsMap() && (section || (value.size() > 0 && !deeper_than_any_key))) {
        walk(value, name, request);
      } else if (!(section && value.IsNull())) {  // an empty section is harmless
        throwNotAKey(name, section ? value_at : key_at, nodeKind(value));
      }
    }
  }

  std::string file_;
  std::map<std::string, std::string> seen_;  ///< dotted name -> where it was first given
};

/// How many YAML documents a text holds, counted without building them.
/// YAML::LoadAll is not used: in yaml-cpp 0.7 (Debian 12's) a document that starts with a token
/// no value can begin with (",n\nA", found by the scenario_yaml fuzz target) is read as a null
/// document that consumes nothing, again and again, so LoadAll never returns and its list of
/// nulls grows until memory runs out (a known yaml-cpp fault, mended upstream after 0.8). A
/// document that starts where the one before it did is that case, and ends the count.
struct DocumentCount {
  int documents = 0;
  bool stuck = false;
  YAML::Mark stuck_at;      ///< where the parser stopped making progress
  YAML::Mark second_start;  ///< the second document's root node
};

class DocumentCounter final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;  ///< each document's start ("---" where there is one)
  std::vector<YAML::Mark> roots;   ///< each document's root node
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& mark) {
    if (roots.size() < starts.size()) roots.push_back(mark);
  }
};

DocumentCount countDocuments(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentCounter counter;
  DocumentCount c;
  while (parser.HandleNextDocument(counter)) {
    ++c.documents;
    const std::size_t n = counter.starts.size();
    if (n > 1 && counter.starts[n - 1].pos == counter.starts[n - 2].pos) {
      c.stuck = true;
      c.stuck_at = counter.starts[n - 1];
      break;
    }
  }
  if (counter.roots.size() > 1) c.second_start = counter.roots[1];
  return c;
}

FileRequest readScenarioFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ScenarioError(path, "", "scenario file not found");
  if (fs::is_directory(path, ec)) {
    throw ScenarioError(path, "", "is a folder, not a scenario file");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  if (!in) throw ScenarioError(path, "", "cannot read the scenario file");

  YAML::Node document;
  try {
    const DocumentCount count = countDocuments(content.str());
    if (count.stuck) {
      throw ScenarioError(at(path, count.stuck_at), "",
                          "malformed YAML: a token that cannot begin a value");
    }
    if (count.documents > 1) {
      throw ScenarioError(
          at(path, count.second_start), "",
          "a scenario file holds one YAML document, found " + std::to_string(count.documents));
    }
    if (count.documents == 0) return {};
    document = YAML::Load(content.str());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(at(path, e.mark), "", "malformed YAML: " + e.msg);
  }
  return YamlCollector(path).collect(document);
}

// ---- Writing -----------------------------------------------------------------------------------

/// A double-quoted YAML scalar: every string round-trips, whatever it holds.
std::string yamlQuoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789ABCDEF";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 0xf];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string yamlComment(const KeySpec& k) {
  std::string c = k.doc;
  if (!k.unit.empty()) c += " [" + k.unit + "]";
  if (k.type == KeyType::kEnum) c += "; one of " + join(k.choices, "|");
  return c;
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> lines;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  if (lines.empty()) lines.emplace_back();
  return lines;
}

}  // namespace

// ---- Public ------------------------------------------------------------------------------------

const KeySpec* findScenarioKey(std::string_view name) {
  const std::optional<std::size_t> index = keyIndex(std::string(name));
  return index ? &scenarioKeys()[*index] : nullptr;
}

const std::vector<KeySpec>& scenarioKeys() { return registry().keys; }

Scenario Scenario::defaults() { return Scenario(registry().defaults, registry().generation); }

Scenario Scenario::fromPreset(const std::string& name) {
  Scenario s = defaults();
  s.applyPreset(name);
  return s;
}

void Scenario::applyPreset(const std::string& name) { applyPresetAt(name, ""); }

void Scenario::applyPresetAt(const std::string& name, const std::string& where) {
  const std::vector<Preset>& presets = scenarioPresets();
  const auto preset =
      std::find_if(presets.begin(), presets.end(), [&](const Preset& p) { return p.name == name; });
  if (preset == presets.end()) {
    std::vector<std::string> names;
    for (const Preset& p : presets) names.push_back(p.name);
    throw ScenarioError(where, "preset",
                        "unknown preset " + quoted(name) + "; valid presets: " + join(names, ", "));
  }
  Scenario next = *this;
  for (const auto& [key, value] : preset->overrides) {
    const std::optional<std::size_t> index = keyIndex(key);
    if (!index) throw std::logic_error("preset '" + name + "' sets unknown key '" + key + "'");
    try {
      next.setFromText(*index, value, "preset " + quoted(name), "");
    } catch (const ScenarioError& e) {
      throw std::logic_error(std::string("scenario presets: ") + e.what());
    }
  }
  *this = std::move(next);
}

void Scenario::mergeYamlFile(const std::string& path) {
  const FileRequest request = readScenarioFile(path);
  std::error_code ec;
  const std::string base_dir = fs::absolute(path, ec).parent_path().string();
  Scenario next = *this;
  if (request.preset) next.applyPresetAt(*request.preset, request.preset_where);
  // The stack's layer goes under the file's own keys, whatever their order in the file.
  const std::optional<std::size_t> stack = keyIndex("stack");
  for (const Assignment& a : request.assignments)
    if (a.index == stack) next.setFromText(a.index, a.text, a.where, base_dir);
  for (const Assignment& a : request.assignments)
    if (a.index != stack) next.setFromText(a.index, a.text, a.where, base_dir);
  *this = std::move(next);
}

void Scenario::set(const std::string& key_equals_value) {
  const std::size_t eq = key_equals_value.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError("--set", key_equals_value,
                        "expected key=value, found " + quoted(key_equals_value));
  }
  set(key_equals_value.substr(0, eq), key_equals_value.substr(eq + 1), "--set");
}

void Scenario::set(const std::string& key, const std::string& value, const std::string& where) {
  const std::optional<std::size_t> index = keyIndex(key);
  if (!index) throwNotAKey(key, where, quoted(value));
  setFromText(*index, value, where, "");
}

void Scenario::setFromText(std::size_t index, const std::string& text, const std::string& where,
                           const std::string& base_dir) {
  if (generation_ != registry().generation) {
    throw std::logic_error("Scenario: made before a plug-in registered components; make it anew");
  }
  values_[index] = parseValue(scenarioKeys()[index], text, where, base_dir);
  if (scenarioKeys()[index].name == "stack") applyStack(std::get<std::string>(values_[index]));
}

void Scenario::applyStack(const std::string& name) {
  const std::vector<Preset>& stacks = scenarioStacks();
  const auto stack =
      std::find_if(stacks.begin(), stacks.end(), [&](const Preset& p) { return p.name == name; });
  // The key's choices are the stacks' names, so an unknown one never gets here.
  if (stack == stacks.end()) throw std::logic_error("no layer for stack '" + name + "'");
  for (const auto& [key, value] : stack->overrides) {
    const std::optional<std::size_t> index = keyIndex(key);
    if (!index) throw std::logic_error("stack '" + name + "' sets unknown key '" + key + "'");
    try {
      values_[*index] = parseValue(scenarioKeys()[*index], value, "stack " + quoted(name), "");
    } catch (const ScenarioError& e) {
      throw std::logic_error(std::string("scenario stacks: ") + e.what());
    }
  }
}

const Scenario::Value& Scenario::valueOf(const std::string& key, const char* getter,
                                         std::initializer_list<KeyType> types) const {
  const std::optional<std::size_t> index = keyIndex(key);
  if (!index) throw std::logic_error(std::string(getter) + ": unknown key '" + key + "'");
  if (generation_ != registry().generation) {
    throw std::logic_error(std::string(getter) +
                           ": scenario made before a plug-in registered components");
  }
  const KeyType type = scenarioKeys()[*index].type;
  if (std::find(types.begin(), types.end(), type) == types.end()) {
    throw std::logic_error(std::string(getter) + ": key '" + key + "' is of type " +
                           typeName(type));
  }
  return values_[*index];
}

bool Scenario::getBool(const std::string& key) const {
  return std::get<bool>(valueOf(key, "Scenario::getBool", {KeyType::kBool}));
}

long long Scenario::getInt(const std::string& key) const {
  return std::get<long long>(valueOf(key, "Scenario::getInt", {KeyType::kInt}));
}

double Scenario::getDouble(const std::string& key) const {
  return std::get<double>(valueOf(key, "Scenario::getDouble", {KeyType::kDouble}));
}

std::string Scenario::getString(const std::string& key) const {
  return std::get<std::string>(
      valueOf(key, "Scenario::getString", {KeyType::kString, KeyType::kPath, KeyType::kEnum}));
}

std::string Scenario::text(const std::string& key) const {
  return valueText(valueOf(key, "Scenario::text",
                           {KeyType::kBool, KeyType::kInt, KeyType::kDouble, KeyType::kString,
                            KeyType::kPath, KeyType::kEnum}));
}

std::string Scenario::toYaml(const std::string& fieldtrack_version) const {
  valueOf("seed", "Scenario::toYaml", {KeyType::kInt});  // checks the registry's generation
  struct Line {
    std::string body, comment;
  };
  std::vector<Line> lines;
  std::vector<std::string> open;
  const std::vector<KeySpec>& keys = scenarioKeys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::vector<std::string> parts = splitDots(keys[i].name);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) {
      ++common;
    }
    open.resize(common);
    for (; open.size() + 1 < parts.size(); open.push_back(parts[open.size()])) {
      lines.push_back({std::string(2 * open.size(), ' ') + parts[open.size()] + ":", ""});
    }
    const std::string value = isText(keys[i].type) ? yamlQuoted(std::get<std::string>(values_[i]))
                                                   : valueText(values_[i]);
    lines.push_back(
        {std::string(2 * open.size(), ' ') + parts.back() + ": " + value, yamlComment(keys[i])});
  }
  std::size_t column = 0;
  for (const Line& l : lines) {
    if (!l.comment.empty()) column = std::max(column, std::min(l.body.size(), kCommentColumnMax));
  }
  std::string out =
      "# The fully resolved fieldtrack scenario: `fieldtrack run THIS_FILE` replays it.\n";
  const std::vector<std::string> version = splitLines(fieldtrack_version);
  out += "# fieldtrack " + version.front() + "\n";
  for (std::size_t i = 1; i < version.size(); ++i) out += "# " + version[i] + "\n";
  for (const Line& l : lines) {
    out += l.body;
    if (!l.comment.empty()) {
      out += std::string(l.body.size() < column ? column - l.body.size() + 2 : 2, ' ');
      out += "# " + l.comment;
    }
    out += "\n";
  }
  return out;
}

nlohmann::json Scenario::toJson() const {
  valueOf("seed", "Scenario::toJson", {KeyType::kInt});  // checks the registry's generation
  nlohmann::json root = nlohmann::json::object();
  const std::vector<KeySpec>& keys = scenarioKeys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::vector<std::string> parts = splitDots(keys[i].name);
    nlohmann::json* node = &root;
    for (std::size_t s = 0; s + 1 < parts.size(); ++s) node = &(*node)[parts[s]];
    std::visit([&](const auto& v) { (*node)[parts.back()] = v; }, values_[i]);
  }
  return root;
}

std::string Scenario::keysTable() {
  std::vector<std::vector<std::string>> rows = {{"KEY", "TYPE", "UNIT", "DEFAULT", "RANGE", "DOC"}};
  for (const KeySpec& k : scenarioKeys()) {
    std::string range = "-";
    if (k.type == KeyType::kInt || k.type == KeyType::kDouble) range = rangeText(k);
    if (k.type == KeyType::kBool) range = "true|false";
    if (k.type == KeyType::kEnum) range = join(k.choices, "|");
    const std::string def = k.default_value.empty() ? "\"\"" : k.default_value;
    rows.push_back({k.name, typeName(k.type), k.unit.empty() ? "-" : k.unit, def, range, k.doc});
  }
  std::vector<std::size_t> width(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    for (std::size_t c = 0; c + 1 < row.size(); ++c) {
      out += row[c] + std::string(width[c] - row[c].size() + 2, ' ');
    }
    out += row.back() + "\n";
  }
  out += "\nPresets (--preset NAME, or `preset: NAME` in a scenario file):\n";
  std::size_t name_width = 0;
  for (const Preset& p : scenarioPresets()) name_width = std::max(name_width, p.name.size());
  for (const Preset& p : scenarioPresets()) {
    std::vector<std::string> sets;
    for (const auto& [key, value] : p.overrides) sets.push_back(key + "=" + value);
    out += "  " + p.name + std::string(name_width - p.name.size() + 2, ' ') + p.doc +
           (sets.empty() ? "" : " (" + join(sets, " ") + ")") + "\n";
  }
  out += "\nStacks (--set stack=NAME, or `stack: NAME`; each sets its layer of keys):\n";
  for (const Preset& p : scenarioStacks()) {
    std::vector<std::string> sets;
    for (const auto& [key, value] : p.overrides) sets.push_back(key + "=" + value);
    out += "  " + p.name +
           std::string(name_width > p.name.size() ? name_width - p.name.size() + 2 : 2, ' ') +
           p.doc + " (" + join(sets, " ") + ")\n";
  }
  return out;
}

}  // namespace ft
