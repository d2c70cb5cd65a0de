#include "semantic_map/detail/polygon_mesh.h"

#include <map>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "core/polygon.h"

namespace kitchenmap {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// Exact_predicates_tag: a simplified outline that touches itself gets its crossing points added.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, CGAL::Default, CGAL::Exact_predicates_tag>;

// Newell's normal: robust for any simple polygon, convex or not.
Eigen::Vector3d newellNormal(const std::vector<Eigen::Vector3d>& outline) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < outline.size(); ++k) {
    const Eigen::Vector3d& a = outline[k];
    const Eigen::Vector3d& b = outline[(k + 1) % outline.size()];
    n += Eigen::Vector3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()), (a.x() - b.x()) * (a.y() + b.y()));
  }
  return n.norm() > 0 ? n.normalized() : Eigen::Vector3d::UnitZ();
}

}  // namespace

sim::TriangleMesh triangulatePolygon(const std::vector<Eigen::Vector3d>& outline) {
  sim::TriangleMesh mesh;
  if (outline.size() < 3) return mesh;
  const Eigen::Vector3d n = newellNormal(outline), u = n.unitOrthogonal(), v = n.cross(u);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : outline) centre += p;
  centre /= double(outline.size());
  std::vector<Eigen::Vector2d> flat;
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles;
  for (const auto& p : outline) {
    flat.emplace_back(u.dot(p - centre), v.dot(p - centre));
    handles.push_back(cdt.insert(Cdt::Point(flat.back().x(), flat.back().y())));
  }
  for (std::size_t k = 0; k < handles.size(); ++k)
    if (handles[k] != handles[(k + 1) % handles.size()]) cdt.insert_constraint(handles[k], handles[(k + 1) % handles.size()]);
  std::map<Cdt::Vertex_handle, int> index;
  const auto vertexOf = [&](Cdt::Vertex_handle h) {
    const auto [it, added] = index.emplace(h, int(mesh.vertices.size()));
    if (added) mesh.vertices.push_back(centre + u * h->point().x() + v * h->point().y());
    return it->second;
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int i = 0; i < 3; ++i) c += Eigen::Vector2d(f->vertex(i)->point().x(), f->vertex(i)->point().y()) / 3;
    if (!insidePolygon(flat, c)) continue;
    mesh.faces.push_back({vertexOf(f->vertex(0)), vertexOf(f->vertex(1)), vertexOf(f->vertex(2))});
  }
  mesh.face_part.assign(mesh.faces.size(), 0);
  return mesh;
}

}  // namespace kitchenmap
