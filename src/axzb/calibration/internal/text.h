// Plain-words helpers shared by the warnings of the calibration layer.
#ifndef AXZB_CALIBRATION_INTERNAL_TEXT_H_
#define AXZB_CALIBRATION_INTERNAL_TEXT_H_

#include <string>
#include <vector>

namespace axzb::internal {

// The first `max_items` items joined by ", ", then ", ..." when there are
// more: "pairs[3], pairs[7], ...".
inline std::string ListFirst(const std::vector<std::string>& items, size_t max_items = 10) {
  std::string list;
  for (size_t i = 0; i < items.size() && i < max_items; ++i) list += (i ? ", " : "") + items[i];
  if (items.size() > max_items) list += ", ...";
  return list;
}

}  // namespace axzb::internal

#endif  // AXZB_CALIBRATION_INTERNAL_TEXT_H_
