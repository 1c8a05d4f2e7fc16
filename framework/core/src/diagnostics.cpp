#include "aom/core/diagnostics.hpp"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace aom::core {

std::string Problem::format() const {
  std::string out = location.file;
  if (location.line > 0) out += ":" + std::to_string(location.line);
  out += ": ";
  if (!key.empty()) out += key + ": ";
  return out + message;
}

void Problems::add(Location location, std::string key, std::string message) {
  items_.push_back({std::move(location), std::move(key), std::move(message)});
}

bool Problems::has(const Location& location, const std::string& key) const {
  for (const auto& item : items_)
    if (item.key == key && item.location.file == location.file && item.location.line == location.line) return true;
  return false;
}

std::string withArticle(const std::string& noun) {
  const bool vowel = !noun.empty() && std::string("aeiou").find(noun[0]) != std::string::npos;
  return (vowel ? "an " : "a ") + noun;
}

std::vector<std::string> Problems::formatted() const {
  std::vector<std::size_t> order(items_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto& la = items_[a].location;
    const auto& lb = items_[b].location;
    return std::tie(la.file, la.line) < std::tie(lb.file, lb.line);
  });
  std::vector<std::string> lines;
  for (const std::size_t i : order) lines.push_back(items_[i].format());
  return lines;
}

namespace {

// Optimal string alignment distance (Levenshtein plus adjacent transposition),
// so that "max_iteratoins" is one edit from "max_iterations".
std::size_t editDistance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

}  // namespace

std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  // Plausible typo: at most a third of the word edited (at least one edit
  // allowed), and never the whole word ("c" is no typo of "a").
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(1, word.size() / 3) + 1;
  for (const auto& candidate : candidates) {
    const std::size_t distance = editDistance(word, candidate);
    if (distance < best_distance && distance < word.size()) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string match = closestMatch(word, candidates);
  return match.empty() ? "" : "; did you mean '" + match + "'?";
}

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

}  // namespace aom::core
