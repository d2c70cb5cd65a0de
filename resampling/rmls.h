#pragma once
// Robust moving least squares (RMLS, Rusu et al. section III-C): resamples a cloud onto a smooth
// surface with an even density, fills small holes, and stays robust when up to half of a local
// neighbourhood is outliers.
//
// 1. Coordinates are normalised by the bounding-box diagonal; the Gaussian weight factor is
//    h = mu + k * sigma of the points' mean distances to their nearest neighbours.
// 2. Initial guess: one per occupied cell of the grid of step s (cell s * floor(p / s)), at the
//    centroid of the cell's points rather than its corner: a guess on the surface gets a
//    neighbourhood that meets the surface in a full disc (corners lie up to a step off it, and
//    measured 5-25% worse against PCL's MLS), and the output keeps one point per cell.
//    Hole filling adds guesses in empty cells next to occupied ones that the local surface passes
//    through and that lie inside the surface: surrounded by input points (small largest angle
//    gap; points isolated among their neighbours, as sparse outliers are, do not count). Rounds
//    repeat until holes up to `max_hole_steps` across are closed. Where the input has oriented
//    normals (step 8), an opening through the material is told from a hole in the data by its
//    walls: input points behind the surface whose normals, at right angles to it, face the
//    candidate from all round (no gap over 180 degrees) line a tunnel, such as a mug's handle,
//    and it is left open.
// 3. Every guess gets the input points within `radius` (3 h by default), weighted by
//    exp(-d^2 / b^2) with b the radius: as wide as PCL's MLS at the same radius, so that
//    noise is averaged as strongly; h sets the scale of the neighbourhood and inlier band.
// 4. Its local reference plane comes from weighted RANSAC, with an inlier band that adapts to
//    the noise, up to the cloud's typical band (the median over a sample of guesses: outlier
//    clusters a few sigmas off widen a band locally until it holds them, noise does so
//    everywhere); the inliers form the reduced neighbourhood, whose weighted covariance gives
//    plane and curvature. Points of clumps denser than the cloud usually is weigh less.
// 5. A weighted polynomial of the heights over that plane is fitted to the inliers, reweighted
//    with Tukey's biweight, and the guess is projected onto it; the normal comes from the
//    polynomial's gradient, the colour is the fitted points' weighted mean. Robustness only
//    costs efficiency on clean data, so plain MLS is used where almost no weight falls outside
//    the band or beyond the typical band from the plain fit (a border's half-disc can get a
//    band well below the noise), or where the robust fit's height agrees with it within
//    the noise (`consistency_in_errors` of its standard errors): outliers that matter pull it
//    farther. Plain MLS takes the neighbours within `radius` of the guess's foot on its plane
//    (a ball round the guess, which can lie a few sigmas off the surface, keeps the rim's points
//    on its side only), all but gross outliers, over their own PCA plane, with Gaussian weights
//    twice as wide (nearer the least-variance uniform weights; the points are all on the
//    surface) and no clump or Tukey weights. Guesses with too little support, too few
//    neighbours for the cloud's density (a few sparse outliers together), or too far from their
//    surface (isolated outliers), are dropped.
// 6. A projection must be backed by the projections around it, within `backing_spacings` of
//    their typical spacing (a step on the grid, the input's spacing when upsampling): at least
//    `min_backing` of them with normals within 25 degrees of its own, and it on their tangent
//    planes, within `max_backing_offset` times the cloud's median of that offset; nor may it lie
//    farther than that beyond the tangent plane of a projection of another surface (more than 45
//    degrees off) that has most of its backers on the other side. A guess in a cell that only
//    outliers occupy (a cluster off an edge, a clump of sparse outliers) can find a plane of its
//    own there, the cluster's or a chamfer across the edge, which no surface round it
//    continues, or a surface's plane extended past the edge where another surface meets it;
//    such projections are dropped.
// 7. Guesses of neighbouring cells that land on the same surface in the same cell (a noisy
//    surface spreads over two cells across) become one point, their mean: the output keeps one
//    point per cell, and the two, each pulled towards the points of its own cell, even out.
// 8. Where the input has normals facing the sensors (`normal_sides`), the two sides of a wall
//    thinner than the neighbourhood (a bowl's, a plate's) face away from each other, where a
//    surface seen doubled by misregistered scans faces one way. So a cell whose points face both
//    ways gets a guess for each side, each guess is fitted to the points facing its way only
//    (normals within 90 degrees of its points' mean), and projections facing opposite ways
//    neither back nor merge with each other: thin walls stay two surfaces, a doubled surface
//    becomes one.
#include <cstddef>
#include <cstdint>

#include "core/cloud.h"

namespace kitchenmap {

struct RmlsParams {
  double step = 0.005;              // metres: output grid step (smaller than the spacing upsamples)
  double radius = 0.0;              // metres: neighbourhood of a guess; 0: radius_in_steps, or 3 h (at least 1.5 steps)
  double radius_in_steps = 0.0;     // with radius 0: this many steps (small objects, where 3 h spans most of the object); 0: 3 h
  int polynomial_order = 2;         // 0 (plane), 1 or 2; lowered where too few inliers
  bool fill_holes = true;
  int max_hole_steps = 5;           // widest hole (in steps) that filling is meant to close
  double hole_angle_gap = 1.5707963;  // radians: a fill candidate must see no larger gap around it
  int weight_neighbours = 30;       // k of the mean neighbour distances that define h
  double weight_stddev_multiplier = 1.0;  // k in h = mu + k * sigma
  double density_radius_in_h = 0.5;  // neighbour counts within this many h: over-dense points weigh typical / own,
                                     // locally isolated ones do not count in hole filling's surround test (0: off)
  double bandwidth_in_radii = 1.0;  // Gaussian weights exp(-d^2 / b^2) with b this many radii ...
  double plain_bandwidth_in_radii = 2.0;  // ... and this many in plain MLS, whose neighbours are all on the surface
  double inlier_distance = 0.0;     // metres: WRANSAC inlier band; 0: h / 2
  int min_support = 8;              // fewer plane inliers than this: the guess is dropped
  double min_density_share = 0.1;   // fewer neighbours than a surface this share of the cloud's median density
                                    // would give: the guess is dropped (clumps of sparse outliers; 0: off)
  double band_sigmas = 2.5;         // WRANSAC band adapts to 2.5 robust sigmas of the noise (0: fixed) ...
  double band_cap_in_typical = 1.0;  // ... up to this many times the median band of a sample of guesses
                                     // (outlier clusters widen a band locally, the cloud's noise everywhere; 0: no cap)
  int robust_iterations = 2;        // Tukey reweightings of the robust polynomial fit (0: plain weighted LSQ of the inliers)
  double tukey_cutoff_sigmas = 2.5;  // Tukey's biweight gives no weight to residuals beyond this many robust sigmas
  double clean_outside_share = 0.06;  // less weight than this outside the WRANSAC band: fit as plain MLS at once ...
  double clean_residual_share = 0.03;  // ... as also where plain MLS leaves less than this beyond the typical band
  double consistency_in_errors = 1.0;  // else plain MLS still, if the robust fit's height is within this many of its standard errors
  double max_move_steps = 1.5;      // a guess moved farther (in steps) onto its surface is dropped
  double backing_spacings = 2.0;    // a projection's backing: the projections within this many of their typical spacings ...
  int min_backing = 3;              // ... of which at least this many share its orientation (fewer: dropped; 0: no backing check) ...
  double max_backing_offset = 3.0;  // ... and it lies on their tangent planes, and no farther beyond another surface's from them, within this many times the cloud's median (0: neither checked)
  bool normal_sides = true;         // input normals face the sensors: fit each side of a thin wall apart (step 8; false: their sign means nothing)
  double ransac_confidence = 0.99;
  int ransac_min_iterations = 3;    // the confidence sets how many more are drawn
  int ransac_max_iterations = 100;
  unsigned seed = 1;
  int threads = 0;                  // 0: all hardware threads
};

struct RmlsResult {
  CloudData cloud;            // xyz, normals, curvature, and colour when the input has it
  std::size_t grid_points = 0;   // initial guesses from occupied cells
  std::size_t hole_points = 0;   // guesses added by hole filling
  std::size_t dropped = 0;       // guesses without a usable neighbourhood, or unbacked
  std::size_t unbacked = 0;      // guesses dropped as no surface round them backs their projection (also in `dropped`)
  std::size_t merged = 0;        // guesses merged into another's point (the same surface in the same cell)
  double h = 0;                  // metres
  double radius = 0;             // metres, as used
  double inlier_distance = 0;    // metres, as used
};

// InputError when step or radius is not positive or the grid would be too fine for the extent.
RmlsResult resampleRmls(const CloudData& input, const RmlsParams& params);

}  // namespace kitchenmap
