// What a detector found in one image: a subset of a target's points (by id,
// target.h) and where each is in the image, pixels (OpenCV's convention: the
// centre of the top-left pixel is (0, 0)).
#ifndef AXZB_IMAGES_OBSERVATION_H_
#define AXZB_IMAGES_OBSERVATION_H_

#include <vector>

#include <Eigen/Core>

namespace axzb {

struct TargetObservation {
  std::vector<int> ids;                   // into Target::Points(), ascending
  std::vector<Eigen::Vector2d> pixels;    // one per id
  size_t size() const { return ids.size(); }
};

}  // namespace axzb

#endif  // AXZB_IMAGES_OBSERVATION_H_
