#pragma once
// Flat objects on a support surface (a book, a board, a rimless plate): they end below where
// objects begin (tabletop_objects.h), which is as low as the surface's noise and the feet of
// objects standing together allow, so they are found by their tops instead: points above the
// noise whose normals point up, clustered. A cluster is an object when its top stands out of the
// surface around it by more than the noise there. The feet of objects standing together have
// side walls, not tops, so they do not join here.
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "segmentation/support_surfaces.h"
#include "segmentation/tabletop_objects.h"

namespace kitchenmap {

struct FlatBand {
  double noise_height = 0;   // metres above the surface: lower points may be its noise
  double object_height = 0;  // metres: where the objects already found begin
  bool hasRoom() const;      // whether anything fits between the two
};

// The points on the surface below where objects begin: the surface itself and what is flat on
// it; `tops` are those above its noise that face up. The caller offers them from its own pass
// over the cloud (findObjectsOn), so that the cloud is read once per surface, then settles them.
class LowPoints {
 public:
  LowPoints(const SupportSurface& surface, const FlatBand& band, const ObjectParams& params);
  // Point `index` of the cloud, `h` above the surface and inside its outline: kept when in the band.
  void offer(const Point& point, std::uint32_t index, double h);
  // Once all are offered: where the surface's noise leaves no room below where objects begin (a
  // fused model of noisy scans: a plate 2 cm tall among points spread 2.5 cm), the heights become
  // their means over `flat_smoothing_radius` and the band's noise height that of the means, so
  // that a flat object shows as a level above the surface's; then the tops.
  void settle(const ObjectParams& params, int threads);
  const FlatBand& band() const { return band_; }
  // Tops closer than this are one flat part: the cluster distance, or where the heights are
  // means, the width they are averaged over (flat objects closer than that blend into one level;
  // a rimmed plate's rim, its lowest points averaged with its well, would come in arcs).
  double topDistance() const { return top_distance_; }

  Cloud cloud;
  std::vector<std::uint32_t> origin;  // indices into the cloud
  std::vector<double> height;
  Cloud tops;

 private:
  Eigen::Vector3d up_;
  FlatBand band_;
  double cos_top_;
  double top_distance_;
  std::vector<char> faces_up_;
};

// Adds the flat objects among `low` on `surface` (number `s` of those searched) to `objects`,
// which holds the objects found standing on it. A flat part whose centre lies inside one of
// those, or which reaches under the side of one, is its foot or its bottom and joins it; one
// that holds a whole object is what that object stands on.
void addFlatObjects(const Cloud& cloud, const SupportSurface& surface, std::size_t s, const LowPoints& low,
                    const ObjectParams& params, int threads, std::vector<ObjectCandidate>& objects);

}  // namespace kitchenmap
