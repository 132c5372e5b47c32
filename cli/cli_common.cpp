#include "cli/cli_common.h"

#include <csignal>

#include <algorithm>
#include <cctype>
#include <iostream>
#include <mutex>
#include <regex>

namespace rotpatch::cli {

namespace {

constexpr std::size_t kWarningsShown = 5;

std::mutex& warningMutex() {
  static std::mutex m;
  return m;
}

std::vector<std::string>& pendingWarnings() {
  static std::vector<std::string> w;
  return w;
}

// Warnings that differ only in their numbers share a key.
std::string warningKey(const std::string& w) {
  std::string k;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(w[i]))) {
      if (k.empty() || k.back() != '#') k += '#';
    } else if (!(w[i] == '.' && !k.empty() && k.back() == '#' && i + 1 < w.size() &&
                 std::isdigit(static_cast<unsigned char>(w[i + 1])))) {
      k += w[i];
    }
  }
  return k;
}

bool wordChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
}

// One line for alike warnings: what they share once, the parts that differ listed (the first
// five) in braces, and the count.
std::string summaryLine(const std::vector<std::string>& group, int total) {
  const std::string& first = group.front();
  std::size_t shortest = first.size();
  for (const auto& w : group) shortest = std::min(shortest, w.size());
  std::size_t p = 0;
  while (p < shortest && std::all_of(group.begin(), group.end(),
                                     [&](const std::string& w) { return w[p] == first[p]; }))
    ++p;
  while (p > 0 && wordChar(first[p - 1])) --p;
  std::size_t s = 0;
  while (s < shortest - p &&
         std::all_of(group.begin(), group.end(), [&](const std::string& w) {
           return w[w.size() - 1 - s] == first[first.size() - 1 - s];
         }))
    ++s;
  while (s > 0 && wordChar(first[first.size() - s])) --s;
  std::vector<std::string> middles;
  bool comma = false;
  for (std::size_t k = 0; k < group.size() && k < kWarningsShown; ++k) {
    middles.push_back(group[k].substr(p, group[k].size() - p - s));
    comma = comma || middles.back().find(',') != std::string::npos;
  }
  std::string line = first.substr(0, p) + "{";
  for (std::size_t k = 0; k < middles.size(); ++k)
    line += (k ? (comma ? "; " : ", ") : "") + middles[k];
  line += (comma ? "; ...}" : ", ...}") + first.substr(first.size() - s);
  return line + " (" + std::to_string(total) + " warnings, the first " +
         std::to_string(kWarningsShown) + " shown; --verbose prints each)";
}

}  // namespace

GlobalOptions& globalOptions() {
  static GlobalOptions options;
  return options;
}

std::string withoutStagingPaths(std::string text) {
  static const std::regex staged("\\.(tmp|old)-[0-9]+-[0-9]+");
  static const std::regex exportDir("/\\.export-[0-9]+(/|$)");
  static const std::regex atomicFile("\\.tmp\\.[0-9]+\\.[0-9]+");
  text = std::regex_replace(text, staged, "");
  text = std::regex_replace(text, exportDir, "$1");
  return std::regex_replace(text, atomicFile, "");
}

std::vector<std::string> summariseWarnings(const std::vector<std::string>& warnings) {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> distinct;  // per key, in order of appearance
  std::vector<std::vector<int>> counts;
  for (const auto& w : warnings) {
    const std::string k = warningKey(w);
    auto it = std::find(keys.begin(), keys.end(), k);
    if (it == keys.end()) {
      keys.push_back(k);
      distinct.emplace_back();
      counts.emplace_back();
      it = keys.end() - 1;
    }
    const auto g = static_cast<std::size_t>(it - keys.begin());
    const auto at = std::find(distinct[g].begin(), distinct[g].end(), w);
    if (at == distinct[g].end()) {
      distinct[g].push_back(w);
      counts[g].push_back(1);
    } else {
      ++counts[g][static_cast<std::size_t>(at - distinct[g].begin())];
    }
  }
  std::vector<std::string> lines;
  for (std::size_t g = 0; g < keys.size(); ++g) {
    if (distinct[g].size() > kWarningsShown) {
      int total = 0;
      for (int c : counts[g]) total += c;
      lines.push_back(summaryLine(distinct[g], total));
      continue;
    }
    for (std::size_t k = 0; k < distinct[g].size(); ++k)
      lines.push_back(distinct[g][k] +
                      (counts[g][k] > 1 ? " (" + std::to_string(counts[g][k]) + " times)" : ""));
  }
  return lines;
}

void warn(const std::string& line) {
  if (globalOptions().quiet) return;
  const std::string text = withoutStagingPaths(line);
  std::lock_guard<std::mutex> lock(warningMutex());
  if (globalOptions().verbose) std::cerr << "rotpatch: warning: " << text << std::endl;
  else pendingWarnings().push_back(text);
}

void flushWarnings() {
  std::vector<std::string> pending;
  {
    std::lock_guard<std::mutex> lock(warningMutex());
    pending.swap(pendingWarnings());
  }
  for (const auto& line : summariseWarnings(pending))
    std::cerr << "rotpatch: warning: " << line << "\n";
  std::cerr << std::flush;
}

namespace {
volatile std::sig_atomic_t gInterruptSignal = 0;
}  // namespace

void recordInterruptSignal(int signal) noexcept { gInterruptSignal = signal; }

int interruptExitCode() { return gInterruptSignal == SIGTERM ? kExitTerminated : kExitInterrupted; }

int reportFailure(const Status& status) {
  flushWarnings();
  std::cerr << "rotpatch: " << withoutStagingPaths(status.message()) << std::endl;
  switch (status.code()) {
    case ErrorCode::kOk:
      return kExitOk;
    case ErrorCode::kInvalidInput:
    case ErrorCode::kIo:
      return kExitBadInput;
    case ErrorCode::kInterrupted:
      return interruptExitCode();  // 130 after SIGINT (or none), 143 after SIGTERM
    default:
      return kExitFailure;
  }
}

int editDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.empty()) return "";
  std::string best;
  int bestDistance = 0;
  for (const auto& c : candidates) {
    if (c == word) return c;
    int d = editDistance(word, c);
    // "eps_s" for "segmentation.eps_s", "--eps" for "--eps-s": as good as one typo.
    const bool suffix = c.size() > word.size() + 1 &&
                        c.compare(c.size() - word.size(), word.size(), word) == 0 &&
                        c[c.size() - word.size() - 1] == '.';
    const bool prefix = word.find_first_not_of('-') != std::string::npos &&
                        word.size() - word.find_first_not_of('-') >= 3 && c.rfind(word, 0) == 0;
    if (suffix || prefix) d = std::min(d, 1);
    if (best.empty() || d < bestDistance) {
      best = c;
      bestDistance = d;
    }
  }
  const int allowed = std::max(1, static_cast<int>(word.size()) / 3);
  return bestDistance <= allowed ? best : "";
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string m = closestMatch(word, candidates);
  return m.empty() ? "" : " (did you mean " + m + "?)";
}

}  // namespace rotpatch::cli
