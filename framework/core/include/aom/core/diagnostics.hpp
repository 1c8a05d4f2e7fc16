#pragma once
// Problems found in configs and plugin libraries, reported all together as
// `FILE:LINE: key.path: message`.
#include <string>
#include <vector>

namespace aom::core {

/// Where a config value was written. line is 1-based; 0 when unknown.
struct Location {
  std::string file;  ///< as the user named it, "--set" for command-line overrides
  int line = 0;
};

struct Problem {
  Location location;
  std::string key;  ///< dotted path: "camera.width"; empty for whole-file problems
  std::string message;

  std::string format() const;
};

/// Collects problems; sorted by file and line when printed.
class Problems {
 public:
  void add(Location location, std::string key, std::string message);
  bool empty() const { return items_.empty(); }
  /// True when a problem was already reported for this key at this location.
  bool has(const Location& location, const std::string& key) const;
  std::size_t size() const { return items_.size(); }
  const std::vector<Problem>& items() const { return items_; }
  std::vector<std::string> formatted() const;  ///< stable order: file, line, then insertion

 private:
  std::vector<Problem> items_;
};

/// The candidate closest to `word` when it is a plausible typo, else "".
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);
/// "; did you mean 'x'?" or "".
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates);
/// "a camera", "an arm".
std::string withArticle(const std::string& noun);
std::string joined(const std::vector<std::string>& items, const std::string& separator = ", ");

}  // namespace aom::core
