#pragma once
// An independent parse of the occurrence entities of a STEP assembly (Part 21 text), for what
// OpenCASCADE's XCAF reader does not expose: the names of nested occurrences given by
// SPECIFIED_HIGHER_USAGE_OCCURRENCE (OpenCASCADE 7.6 reads SHUOs only as the target of a styled
// item, and never their names). Written for the tests, sharing no code with the writer.

#include <cctype>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/test_support.h"

namespace rotpatch::testing {

/// One NEXT_ASSEMBLY_USAGE_OCCURRENCE or SPECIFIED_HIGHER_USAGE_OCCURRENCE.
struct StepOccurrence {
  long entity = 0;
  std::string id, name;
  long relating = 0, related = 0;  ///< product definitions
  long upper = 0, next = 0;        ///< SHUO: upper_usage, next_usage (NAUOs)
};

struct StepOccurrences {
  bool ok = false;
  std::map<long, StepOccurrence> nauo;  ///< by entity
  std::vector<StepOccurrence> shuo;     ///< in file order
  /// SHUO name by (name of its upper usage, name of its next usage).
  std::map<std::pair<std::string, std::string>, std::string> nestedNames;
};

namespace detail {

/// The top-level parameters of an entity's parameter list "(a,b,(c,d),'e')": raw text each.
inline std::vector<std::string> splitParameters(const std::string& list) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  bool quoted = false;
  for (char c : list) {
    if (c == '\'') quoted = !quoted;
    if (!quoted && std::isspace(static_cast<unsigned char>(c))) continue;
    if (!quoted && c == '(' && depth++ == 0) continue;
    if (!quoted && c == ')' && --depth == 0) break;
    if (!quoted && c == ',' && depth == 1) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  return out;
}

inline std::string unquote(const std::string& s) {
  if (s.size() < 2 || s.front() != '\'' || s.back() != '\'') return s;
  std::string out;
  for (size_t i = 1; i + 1 < s.size(); ++i) {
    out += s[i];
    if (s[i] == '\'' && s[i + 1] == '\'') ++i;
  }
  return out;
}

inline long reference(const std::string& s) {
  return s.size() > 1 && s[0] == '#' ? std::stol(s.substr(1)) : 0;
}

}  // namespace detail

/// Reads the occurrences of a STEP file; `ok` only if every SHUO is consistent with its two
/// NAUOs and names a distinct occurrence.
inline StepOccurrences readStepOccurrences(const std::string& path) {
  StepOccurrences r;
  const std::string text = readText(path);
  const size_t data = text.find("DATA;");
  if (data == std::string::npos) return r;
  // Entities "#n=TYPE(...);" with ';' inside strings skipped.
  size_t i = data + 5;
  while (true) {
    const size_t hash = text.find('#', i);
    if (hash == std::string::npos) break;
    size_t end = hash;
    bool quoted = false;
    for (; end < text.size(); ++end) {
      if (text[end] == '\'') quoted = !quoted;
      if (!quoted && text[end] == ';') break;
    }
    if (end >= text.size()) return r;
    const std::string entity = text.substr(hash, end - hash);
    i = end + 1;
    const size_t eq = entity.find('=');
    if (eq == std::string::npos) continue;
    const long id = std::stol(entity.substr(1, eq - 1));
    size_t k = eq + 1;
    while (k < entity.size() && std::isspace(static_cast<unsigned char>(entity[k]))) ++k;
    const size_t open = entity.find('(', k);
    if (open == std::string::npos) continue;
    const std::string type = entity.substr(k, open - k);
    const bool isNauo = type == "NEXT_ASSEMBLY_USAGE_OCCURRENCE";
    const bool isShuo = type == "SPECIFIED_HIGHER_USAGE_OCCURRENCE";
    if (!isNauo && !isShuo) continue;
    const auto p = detail::splitParameters(entity.substr(open));
    if (p.size() != (isNauo ? 6u : 8u)) return r;
    StepOccurrence o;
    o.entity = id;
    o.id = detail::unquote(p[0]);
    o.name = detail::unquote(p[1]);
    o.relating = detail::reference(p[3]);
    o.related = detail::reference(p[4]);
    if (isShuo) {
      o.upper = detail::reference(p[6]);
      o.next = detail::reference(p[7]);
      r.shuo.push_back(o);
    } else {
      r.nauo[id] = o;
    }
  }
  for (const auto& s : r.shuo) {
    auto u = r.nauo.find(s.upper), n = r.nauo.find(s.next);
    if (u == r.nauo.end() || n == r.nauo.end()) return r;
    // The SHUO relates the upper usage's assembly to the next usage's component, and the
    // next usage lies in the product the upper usage places.
    if (s.relating != u->second.relating || s.related != n->second.related ||
        n->second.relating != u->second.related)
      return r;
    if (!r.nestedNames.emplace(std::make_pair(u->second.name, n->second.name), s.name).second)
      return r;  // two SHUOs for one occurrence
  }
  r.ok = true;
  return r;
}

}  // namespace rotpatch::testing
