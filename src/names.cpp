#include "wbik/errors.hpp"

#include <algorithm>
#include <cctype>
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

}  // namespace

std::vector<std::string> nearestNames(std::string_view name,
                                      const std::vector<std::string>& candidates,
                                      std::size_t max_count) {
  std::vector<std::pair<std::size_t, const std::string*>> scored;
  const std::size_t tolerance = std::max<std::size_t>(2, (name.size() + 1) / 2);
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
  std::string message = "unknown " + std::string(kind) + " '" + std::string(name) + "'";
  const std::vector<std::string> near = nearestNames(name, candidates);
  auto list = [](const std::vector<std::string>& names) {
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i)
      text += (i ? ", '" : "'") + names[i] + "'";
    return text;
  };
  if (!near.empty()) {
    message += "; did you mean " + list(near) + "?";
  } else if (candidates.empty()) {
    message += "; the model has none";
  } else if (candidates.size() <= 8) {
    message += "; known: " + list(candidates);
  } else {
    message += " (the model has " + std::to_string(candidates.size()) + ")";
  }
  return message;
}

}  // namespace wbik
