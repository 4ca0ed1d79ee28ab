#include "image_journal.hpp"

#include <stdexcept>
#include <string>

namespace creepkit::io::detail {

void ImageJournal::record(std::int64_t frame, const std::vector<Eigen::Vector3i>& previous,
                          const std::vector<Eigen::Vector3i>& current) {
  if (previous.size() != current.size())
    throw std::logic_error("ImageJournal::record: " + std::to_string(previous.size()) + " previous and " +
                           std::to_string(current.size()) + " current counters");
  if (!changes_.empty() && frame <= changes_.back().frame)
    throw std::logic_error("ImageJournal::record: frame " + std::to_string(frame) + " recorded after frame " +
                           std::to_string(changes_.back().frame));
  for (std::size_t i = 0; i < current.size(); ++i)
    if (current[i] != previous[i]) changes_.push_back({frame, i, current[i]});
}

std::vector<Eigen::Vector3i> ImageJournal::images_at(std::int64_t frame, std::size_t n) const {
  std::vector<Eigen::Vector3i> image(n, Eigen::Vector3i::Zero());
  for (const Change& c : changes_) {
    if (c.frame > frame) break;
    if (c.grain < n) image[c.grain] = c.image;
  }
  return image;
}

}  // namespace creepkit::io::detail
