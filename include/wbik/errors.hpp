#pragma once
// Exceptions thrown by wbik at set-up time. The hot path never throws; it reports status values.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wbik {

/// A model could not be built or queried: a bad URDF, inconsistent limits, an unknown name.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Up to `max_count` names of `candidates` closest to `name` (edit distance, case-insensitive),
/// best first; names further than about half of `name`'s length are left out.
std::vector<std::string> nearestNames(std::string_view name,
                                      const std::vector<std::string>& candidates,
                                      std::size_t max_count = 3);
/// As above with an explicit largest edit distance.
std::vector<std::string> nearestNames(std::string_view name,
                                      const std::vector<std::string>& candidates,
                                      std::size_t max_count, std::size_t tolerance);

/// "unknown <kind> 'name'; did you mean 'a', 'b'?": up to 8 names close in spelling or containing
/// `name` (or contained in it); all names when there are at most 8; otherwise, when nothing is
/// close, the count and the 8 nearest anyway.
std::string unknownNameMessage(std::string_view kind, std::string_view name,
                               const std::vector<std::string>& candidates);

}  // namespace wbik
