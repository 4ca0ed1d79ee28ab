#pragma once
// Private: the image counters that core::unwrap_images() derived for a file without stored ones, kept for
// random access as a sparse list of changes. A reader records frames in increasing order; images_at(k)
// replays the changes of frames ≤ k.
// Memory: one entry (frame, grain, new counters) per grain and frame whose counters change, i.e. per
// boundary crossing. images_at(k) costs O(N + changes recorded up to frame k). Deterministic.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace creepkit::io::detail {

class ImageJournal {
 public:
  /// Records frame k's counters `current` against frame k−1's `previous` (same size). Frames must be
  /// recorded in increasing order; frame 0's counters are 0 and need no record.
  void record(std::int64_t frame, const std::vector<Eigen::Vector3i>& previous,
              const std::vector<Eigen::Vector3i>& current);
  /// The counters of frame k for n grains (0 before the first recorded change). Pre: frame k was recorded
  /// or precedes the last recorded frame.
  std::vector<Eigen::Vector3i> images_at(std::int64_t frame, std::size_t n) const;
  /// Recorded changes (boundary crossings).
  std::size_t changes() const { return changes_.size(); }

 private:
  struct Change {
    std::int64_t frame;
    std::size_t grain;
    Eigen::Vector3i image;
  };
  std::vector<Change> changes_;
};

}  // namespace creepkit::io::detail
