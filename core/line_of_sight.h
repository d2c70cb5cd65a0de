#pragma once
// What sensors saw of a point in space: whether one of them looked through it and saw something
// beyond it (the point is empty), or saw a surface there (seen), or saw something in front of
// it (hidden), or none saw anything in its direction at all (the point lay outside their fields
// of view). Each sensor's view is the nearest range it saw per direction (bins of a fixed angle,
// from the points that it saw, `views`): a direction one sensor saw nothing in tells nothing,
// even where another sensor saw something there. The object stage asks it about the space below
// a floating object; registration about where a pose puts one scan's points in another's view.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"

namespace kitchenmap {

struct Viewpoint {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // in the model's frame
  std::uint64_t view_bit = 0;  // its scan's bit in the model's `views` (CloudData)
};

class LineOfSight {
 public:
  // `views`: one scan bitmask per point of `cloud`. A point is hidden from a sensor that saw
  // something nearer than `tolerance` less than its range, in its direction or the directions
  // next to it.
  LineOfSight(const Cloud& cloud, const std::vector<std::uint64_t>& views, const std::vector<Viewpoint>& viewpoints,
              double tolerance, double bin_degrees = 0.5);

  enum class Sight {
    Empty,      // a sensor saw beyond it in its direction
    Seen,       // not empty, and on what a sensor saw (within the tolerance of the nearest range)
    Hidden,     // neither, and a sensor saw something in front of it
    OutOfView,  // no sensor saw anything in its direction
  };
  Sight sightOf(const Eigen::Vector3d& p) const;

 private:
  struct View {
    Eigen::Vector3d origin;
    std::vector<float> nearest;  // per direction bin, the nearest range seen; infinity where none
  };
  // The bin of a direction from a sensor: azimuth column, elevation row.
  Eigen::Vector2i binOf(const Eigen::Vector3d& direction) const;
  // The nearest range a view saw in the bin and the bins round it.
  float nearestAround(const View& view, const Eigen::Vector2i& bin) const;

  double bin_;  // radians
  int columns_, rows_;
  double tolerance_;
  std::vector<View> views_;
};

}  // namespace kitchenmap
