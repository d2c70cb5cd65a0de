#pragma once
// Point clouds sampled from meshes for training (Rusu et al., section V): points spread evenly
// over every triangle at a constant step, and partial views ray-cast from viewpoints above the
// horizon (a robot sees one side of an object), each with zero-mean Gaussian noise.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/cloud.h"
#include "core/random.h"
#include "simulation/mesh.h"

namespace kitchenmap {

// Points on every triangle, about one per step^2 of area (fractional counts drawn at random), with
// Gaussian noise of sigma `noise` along the face normal; normals unset.
Cloud sampleSurface(const sim::TriangleMesh& mesh, double step, double noise, Random& random);

struct ViewParams {
  double distance = 1.0;            // metres from the object's centre to the sensor
  double min_elevation_deg = 10, max_elevation_deg = 70;  // above the horizon
  double step = 0.004;              // metres between neighbouring rays at the object
  double noise = 0.0;               // metres: range noise sigma
  // The share of the object's height in the image, from its foot, that lies inside the sensor's
  // field of view: below 1 the view's upper edge cuts the object off, as a camera pitched down
  // cuts off the tops of tall objects on a counter.
  double kept_share = 1.0;
};

// A kept share drawn uniformly from [min_share, max_share]; max_share without a draw where the
// range is empty, so that whole views leave the random sequence as it was.
double keptShareBetween(double min_share, double max_share, Random& random);

// What a sensor at a random azimuth and elevation sees of the mesh (first hits), in the mesh's
// frame, with range noise, up to the view's upper edge; normals unset.
Cloud partialView(const sim::TriangleMesh& mesh, const ViewParams& params, Random& random);

}  // namespace kitchenmap
