#include "segmentation/environment.h"

namespace kitchenmap {
namespace {

// Observed where the open cloud shows the front moved, else implied by its class.
std::vector<Articulation> articulationsOf(const Cloud& closed, const std::vector<DetectedFront>& fronts, const Cloud* open,
                                          const ArticulationParams& params) {
  std::vector<std::optional<Articulation>> observed(fronts.size());
  if (open) observed = observeArticulations(fronts, closed, *open, params);
  std::vector<Articulation> out;
  for (std::size_t k = 0; k < fronts.size(); ++k) out.push_back(observed[k] ? *observed[k] : impliedArticulation(fronts[k], params));
  return out;
}

// A table whose edge runs along the tops of fronts just below it is a counter top on cabinets.
void markCounters(std::vector<SupportSurface>& tables, const std::vector<DetectedFront>& fronts, const Eigen::Vector3d& up) {
  constexpr double kMaxDrop = 0.15;   // metres from the top to the fronts' upper edge
  constexpr double kMaxReach = 0.10;  // metres from the top's outline to a front's top centre
  for (SupportSurface& t : tables) {
    const double level = -t.plane[3];
    for (const DetectedFront& f : fronts) {
      const Eigen::Vector3d top = (f.corners[2] + f.corners[3]) / 2;
      const double drop = level - up.dot(top);
      const Eigen::Vector3d under_top = top - kMaxReach * f.normal;  // a step back, under the top
      if (drop >= 0 && drop <= kMaxDrop && (insideOutline(t.polygon, up, top) || insideOutline(t.polygon, up, under_top))) {
        t.kind = "counter";
        break;
      }
    }
  }
}

}  // namespace

EnvironmentModel modelEnvironment(const CloudData& model, const EnvironmentParams& params, const CloudData* open) {
  const Cloud& cloud = model.cloud;
  const std::vector<std::uint64_t> unknown;
  const std::vector<std::uint64_t>& views = model.views.size() == cloud.size() ? model.views : unknown;
  EnvironmentModel m;
  SupportParams support = params.support;
  support.planes.seed = params.seed;
  if (params.tabletop) support.up = dominantPlaneNormal(cloud, params.seed);
  m.up = support.up.normalized();
  for (const Point& p : cloud) m.bounds.extend(p.getVector3fMap().cast<double>());
  if (params.tabletop) {
    std::vector<SupportSurface> pieces = findHorizontalPieces(cloud, support);
    if (!pieces.empty()) m.tables.push_back(pieces.front());
  } else {
    SupportScene scene = findSupportSurfaces(cloud, support, params.ground);
    m.tables = std::move(scene.tables);
    m.shelves = std::move(scene.shelves);
    m.ground = scene.ground;
    FrontParams fronts = params.fronts;
    fronts.up = m.up;
    fronts.seed = fronts.lines.seed = fronts.gap_lines.seed = params.seed;
    const std::vector<PlanePiece> vertical = findVerticalPieces(cloud, fronts);
    m.fronts = findFronts(cloud, vertical, fronts, views);
    m.walls = findWalls(cloud, vertical, m.fronts, m.up, params.walls);
    dropFrontsOnWalls(m.fronts, m.walls, m.up, params.walls);
    m.articulations = articulationsOf(cloud, m.fronts, open ? &open->cloud : nullptr, params.articulation);
    markCounters(m.tables, m.fronts, m.up);
  }
  const std::vector<char> at_walls = pointsAtWalls(cloud, m.walls, m.up, params.walls);
  m.objects = findObjectsOn(cloud, m.tables, params.objects, params.threads, at_walls, views, params.viewpoints);
  if (m.ground && !params.tabletop)
    m.obstacles = findObstacles(cloud, *m.ground, {m.tables, m.shelves, m.fronts, m.objects, at_walls}, params.obstacles,
                                params.threads);
  return m;
}

}  // namespace kitchenmap
