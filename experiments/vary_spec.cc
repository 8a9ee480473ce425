#include "experiments/vary_spec.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

namespace ft {
namespace {

constexpr int kNormalDrawsMax = 100000;  // a truncated normal whose range holds almost nothing

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

/// The trimmed pieces of `s` between the `separator`s.
std::vector<std::string> split(const std::string& s, char separator) {
  std::vector<std::string> items;
  std::size_t begin = 0;
  for (std::size_t at; (at = s.find(separator, begin)) != std::string::npos; begin = at + 1) {
    items.push_back(trim(s.substr(begin, at - begin)));
  }
  items.push_back(trim(s.substr(begin)));
  return items;
}

bool inRange(const KeySpec& k, double v) {
  const bool above = k.min_open ? v > k.min : v >= k.min;
  const bool below = k.max_open ? v < k.max : v <= k.max;
  return above && below;
}

/// The keys of a spec exist, are not `seed` and are listed once.
void checkKeys(const VarySpec& spec, const std::string& body, const std::string& where,
               const Scenario& base) {
  for (const std::string& key : spec.keys) {
    if (findScenarioKey(key) == nullptr) {
      Scenario probe = base;
      probe.set(key, body, where);  // throws, naming the key and the nearest ones
      throw ScenarioError(where, key, "unknown key '" + key + "'");
    }
    if (key == "seed") {
      throw ScenarioError(where, key,
                          "the batch derives every run's seed from the batch seed and the run's "
                          "index; set the batch seed with --seed");
    }
    if (std::count(spec.keys.begin(), spec.keys.end(), key) > 1) {
      throw ScenarioError(where, key, "key '" + key + "' is listed twice");
    }
  }
}

/// What the steps that parse a spec's values share: its name in messages, its first key (named
/// in messages about its values) and the scenario whose parser checks the values.
struct ValueParser {
  const std::string& where;
  const std::string& key;
  const Scenario& base;

  /// The canonical text of one value of key `k`, checked by the scenario's own parser.
  std::string canonical(const std::string& k, const std::string& value) const {
    if (value.empty()) throw ScenarioError(where, k, "empty value in the list");
    Scenario probe = base;
    probe.set(k, value, where);
    return probe.text(k);
  }

  /// A finite number, `what` naming it in the message when it is not one.
  double number(const std::string& value, const char* what) const {
    double v = 0.0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    if (value.empty() || ec != std::errc() || end != value.data() + value.size() ||
        !std::isfinite(v)) {
      throw ScenarioError(where, key,
                          std::string("expected a number for ") + what + ", found '" + value + "'");
    }
    return v;
  }
};

/// A comma list of alternatives, each with a value per key joined by '+'.
void parseAlternatives(const ValueParser& p, const std::string& body, VarySpec& spec) {
  spec.kind = VarySpec::Kind::kAlternatives;
  for (const std::string& item : split(body, ',')) {
    const std::vector<std::string> parts = split(item, '+');
    if (parts.size() != spec.keys.size()) {
      throw ScenarioError(p.where, p.key,
                          "alternative '" + item + "' has " + std::to_string(parts.size()) +
                              " values separated by '+', expected one per key (" +
                              std::to_string(spec.keys.size()) + ")");
    }
    std::vector<std::string> values;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      values.push_back(p.canonical(spec.keys[i], parts[i]));
    }
    spec.values.push_back(values);
  }
}

/// uniform(a,b) or normal(m,s) (`name`) of a real-valued key, from its arguments.
void parseRealDistribution(const ValueParser& p, const std::string& name,
                           const std::vector<std::string>& args, VarySpec& spec) {
  if (findScenarioKey(p.key)->type != KeyType::kDouble) {
    throw ScenarioError(p.where, p.key,
                        name + "(...) draws real numbers, but '" + p.key +
                            "' is not a real-valued key: use choice(...) or a comma list");
  }
  const bool uniform = name == "uniform";
  if (args.size() != 2) {
    throw ScenarioError(p.where, p.key,
                        name + (uniform ? "(a,b)" : "(m,s)") + " takes 2 arguments, found " +
                            std::to_string(args.size()));
  }
  spec.kind = uniform ? VarySpec::Kind::kUniform : VarySpec::Kind::kNormal;
  spec.a = p.number(args[0], uniform ? "a" : "m");
  spec.b = p.number(args[1], uniform ? "b" : "s");
  p.canonical(p.key, args[0]);  // a (or the mean) must be a valid value of the key
  if (uniform) {
    p.canonical(p.key, args[1]);
    if (!(spec.a < spec.b)) {
      throw ScenarioError(p.where, p.key,
                          "uniform(a,b) needs a < b, found a = " + args[0] + ", b = " + args[1]);
    }
  } else if (!(spec.b > 0.0)) {
    throw ScenarioError(
        p.where, p.key,
        "normal(m,s) needs s > 0, found s = " + args[1] + " (for one value use --set)");
  }
}

/// A distribution NAME(args) of one key; `open` is the position of its '(' in `body`.
void parseDistribution(const ValueParser& p, const std::string& body, std::size_t open,
                       VarySpec& spec) {
  const std::string name = trim(body.substr(0, open));
  if (spec.keys.size() != 1) {
    throw ScenarioError(p.where, p.key,
                        name +
                            "(...) varies one key; several keys joined by '+' take a comma "
                            "list of alternatives");
  }
  if (body.back() != ')') {
    throw ScenarioError(p.where, p.key, "expected " + name + "(...) to end with ')'");
  }
  const std::vector<std::string> args = split(body.substr(open + 1, body.size() - open - 2), ',');
  if (name == "uniform" || name == "normal") {
    parseRealDistribution(p, name, args, spec);
  } else if (name == "choice") {
    spec.kind = VarySpec::Kind::kChoice;
    for (const std::string& v : args) spec.values.push_back({p.canonical(p.key, v)});
  } else {
    throw ScenarioError(p.where, p.key,
                        "unknown distribution '" + name +
                            "'; expected uniform(a,b), normal(m,s), choice(v1,v2,...) or a "
                            "comma list of alternatives v1,v2,...");
  }
}

void checkNoValueListedTwice(const ValueParser& p, const VarySpec& spec) {
  for (std::size_t i = 0; i < spec.values.size(); ++i) {
    if (std::find(spec.values.begin(), spec.values.begin() + i, spec.values[i]) !=
        spec.values.begin() + i) {
      std::string joined;
      for (const std::string& v : spec.values[i]) joined += (joined.empty() ? "" : "+") + v;
      throw ScenarioError(p.where, p.key, "value '" + joined + "' is listed twice");
    }
  }
}

}  // namespace

VarySpec parseVarySpec(const std::string& key_equals_spec, const Scenario& base) {
  const std::string where = "--vary " + key_equals_spec;
  const std::size_t eq = key_equals_spec.find('=');
  if (eq == std::string::npos) {
    throw ScenarioError(where, "",
                        "expected key=SPEC, e.g. kinematic.kappa=uniform(0.6,0.9) or "
                        "controller=nmpc,pure_pursuit");
  }
  VarySpec spec;
  spec.text = key_equals_spec;
  spec.keys = split(trim(key_equals_spec.substr(0, eq)), '+');
  const std::string body = trim(key_equals_spec.substr(eq + 1));
  checkKeys(spec, body, where, base);
  const std::string& key = spec.keys.front();
  if (body.empty()) throw ScenarioError(where, key, "no values after '='");

  const ValueParser parser{where, key, base};
  const std::size_t open = body.find('(');
  if (open == std::string::npos) {
    parseAlternatives(parser, body, spec);
  } else {
    parseDistribution(parser, body, open, spec);
  }
  checkNoValueListedTwice(parser, spec);
  return spec;
}

std::string drawVaryValue(const VarySpec& spec, RandomStream& stream) {
  switch (spec.kind) {
    case VarySpec::Kind::kUniform:
      return formatDoubleExact(stream.uniform(spec.a, spec.b));
    case VarySpec::Kind::kNormal: {
      const KeySpec& key = *findScenarioKey(spec.keys.front());
      for (int i = 0; i < kNormalDrawsMax; ++i) {
        const double v = stream.normal(spec.a, spec.b);
        if (inRange(key, v)) return formatDoubleExact(v);
      }
      throw ScenarioError("--vary " + spec.text, spec.keys.front(),
                          "normal(m,s) found no value in the key's range in " +
                              std::to_string(kNormalDrawsMax) + " draws: make s smaller");
    }
    case VarySpec::Kind::kChoice: {
      const auto n = spec.values.size();
      const auto i = std::min(n - 1, static_cast<std::size_t>(stream.uniform() * n));
      return spec.values[i].front();
    }
    case VarySpec::Kind::kAlternatives:
      break;
  }
  throw std::logic_error("drawVaryValue: '" + spec.text + "' lists alternatives, drawn nothing");
}

}  // namespace ft
