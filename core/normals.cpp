#include "core/normals.h"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "core/knn.h"

namespace kitchenmap {
namespace {

void setNormal(Point& p, const Eigen::Vector3f& normal, float curvature) {
  p.normal_x = normal.x();
  p.normal_y = normal.y();
  p.normal_z = normal.z();
  p.curvature = curvature;
}

// The smallest principal direction of the neighbourhood, and its surface variation.
void fitPlane(const Cloud& cloud, const std::uint32_t* idx, std::size_t count, Point& out,
              const Eigen::Vector3f& viewpoint) {
  if (count < 3) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    setNormal(out, Eigen::Vector3f::Constant(nan), nan);
    return;
  }
  // Coordinates relative to the query point keep the double sums well conditioned; the six
  // distinct second moments are summed by hand (the 3x3 outer product would do nine).
  const double ox = out.x, oy = out.y, oz = out.z;
  double sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  for (std::size_t j = 0; j < count; ++j) {
    const Point& p = cloud[idx[j]];
    const double x = p.x - ox, y = p.y - oy, z = p.z - oz;
    sx += x, sy += y, sz += z;
    sxx += x * x, sxy += x * y, sxz += x * z, syy += y * y, syz += y * z, szz += z * z;
  }
  const double inv = 1.0 / double(count);
  const double mx = sx * inv, my = sy * inv, mz = sz * inv;
  const double cxy = sxy * inv - mx * my, cxz = sxz * inv - mx * mz, cyz = syz * inv - my * mz;
  Eigen::Matrix3d covariance;
  covariance << sxx * inv - mx * mx, cxy, cxz,  //
      cxy, syy * inv - my * my, cyz,            //
      cxz, cyz, szz * inv - mz * mz;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);
  const Eigen::Vector3d eig = solver.eigenvalues();  // ascending
  Eigen::Vector3f normal = solver.eigenvectors().col(0).cast<float>();
  if (normal.dot(viewpoint - out.getVector3fMap()) < 0) normal = -normal;
  const double total = eig.sum();
  setNormal(out, normal, total > 0 ? static_cast<float>(std::max(0.0, eig[0]) / total) : 0.0f);
}

}  // namespace

void estimateNormals(Cloud& cloud, const NormalParams& params) {
  const KnnIndex index(cloud, params.threads);
  const std::size_t k = static_cast<std::size_t>(std::max(params.neighbours, 3));
  // Only normal and curvature members are written, never the xyz that other threads' searches read.
  forEachNeighbourhood(index, k, static_cast<float>(params.radius), params.threads, "normals",
                       [&](std::size_t i, const std::uint32_t* idx, const float*, std::size_t found) {
                         fitPlane(cloud, idx, found, cloud[i], params.viewpoint);
                       });
}

}  // namespace kitchenmap
