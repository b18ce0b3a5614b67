#include "wbik/errors.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <numeric>

namespace wbik {
namespace {

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string lowerCase(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::vector<std::string> nearestNames(std::string_view name,
                                      const std::vector<std::string>& candidates,
                                      std::size_t max_count) {
  return nearestNames(name, candidates, max_count, std::max<std::size_t>(2, (name.size() + 1) / 2));
}

std::vector<std::string> nearestNames(std::string_view name,
                                      const std::vector<std::string>& candidates,
                                      std::size_t max_count, std::size_t tolerance) {
  std::vector<std::pair<std::size_t, const std::string*>> scored;
  for (const std::string& candidate : candidates) {
    const std::size_t d = editDistance(name, candidate);
    if (d <= tolerance) scored.emplace_back(d, &candidate);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& l, const auto& r) { return l.first < r.first; });
  std::vector<std::string> best;
  for (std::size_t i = 0; i < scored.size() && i < max_count; ++i)
    best.push_back(*scored[i].second);
  return best;
}

std::string unknownNameMessage(std::string_view kind, std::string_view name,
                               const std::vector<std::string>& candidates) {
  constexpr std::size_t kListed = 8;
  std::string message = "unknown " + std::string(kind) + " '" + std::string(name) + "'";
  auto list = [](const std::vector<std::string>& names) {
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i)
      text += (i ? ", '" : "'") + names[i] + "'";
    return text;
  };
  if (candidates.empty()) return message + "; the model has none";

  // Close in spelling first, then names that contain the given one or are contained in it
  // ("hand" -> "panda_hand"), each group by edit distance.
  std::vector<std::string> near = nearestNames(name, candidates, kListed);
  const std::string lowered = lowerCase(name);
  std::vector<std::pair<std::size_t, const std::string*>> containing;
  if (!lowered.empty())
    for (const std::string& candidate : candidates) {
      const std::string c = lowerCase(candidate);
      const bool related =
          c.find(lowered) != std::string::npos || lowered.find(c) != std::string::npos;
      if (related && std::find(near.begin(), near.end(), candidate) == near.end())
        containing.emplace_back(editDistance(name, candidate), &candidate);
    }
  std::stable_sort(containing.begin(), containing.end(),
                   [](const auto& l, const auto& r) { return l.first < r.first; });
  for (std::size_t i = 0; i < containing.size() && near.size() < kListed; ++i)
    near.push_back(*containing[i].second);
  if (!near.empty()) return message + "; did you mean " + list(near) + "?";
  if (candidates.size() <= kListed) return message + "; known: " + list(candidates);

  // Nothing close: the model's names nearest in edit distance, so that the message still shows
  // what the names look like.
  const std::vector<std::string> closest =
      nearestNames(name, candidates, kListed, std::numeric_limits<std::size_t>::max());
  return message + " (the model has " + std::to_string(candidates.size()) +
         "; the closest: " + list(closest) + ")";
}

}  // namespace wbik
