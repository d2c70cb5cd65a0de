#pragma once
// Procedural kitchens with their ground truth: floor and walls, a row of base cabinets with door
// and drawer fronts (2-4 mm gaps, handles standing proud), optional wall cabinets, an open shelf
// unit, a counter top, a free-standing table, chairs, and objects of daily use on the table and
// the counter. Deterministic per seed. World frame: z up, floor at z = 0, the cabinet row along
// +x against the back wall, fronts facing -y.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "simulation/mesh.h"

namespace kitchenmap::sim {

struct KitchenParams {
  std::uint64_t seed = 1;
  int base_units = 5;              // cabinet units in the row (each 40-80 cm wide)
  bool wall_cabinets = true;
  bool shelf_unit = true;
  int chairs = 2;
  int objects = 6;                 // 3-8 objects on the table and the counter
  std::string mesh_dir;            // optional: <class>/*.{obj,ply,off,stl} meshes to place as objects too
  std::vector<int> open_fronts;    // indices into the fronts: opened (doors 70 deg, drawers 30 cm)
};

// What each triangle (and so each simulated point) belongs to.
struct Part {
  int id = 0;
  std::string kind;   // floor, wall, carcass, front, handle, counter, table, shelf, obstacle, object
  std::string name;   // e.g. "front 3", "table", "object 2 (mug)"
  std::array<std::uint8_t, 3> color{200, 200, 200};
};

struct Front {
  int part = 0;                              // its Part id
  std::string cls;                           // "cabinet" (a door) or "drawer"
  std::array<Eigen::Vector3d, 4> corners;    // closed, formats.md order (counter-clockwise from bottom-left)
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitY();
  std::string articulation;                  // "revolute" or "prismatic"
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // hinge axis (positive angle opens) or pull direction
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(); // a point on the hinge (revolute)
  std::array<double, 2> limits{0, 0};
  std::optional<Eigen::Vector3d> handle;     // centre of the handle
  std::string handle_kind;                   // "bar" or "knob"
  bool open = false;
};

struct Surface {                             // a table, counter or shelf top
  int part = 0;
  std::string cls;                           // "table" or "shelf"
  std::string kind;                          // "table" or "counter" (tables); "shelf"
  double height = 0;                         // above the floor
  std::vector<Eigen::Vector3d> polygon;      // counter-clockwise seen from above
};

struct PlacedObject {
  int part = 0;
  std::string cls;                           // box, can, bottle, bowl, mug, plate
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // origin at the centre of its base
  Eigen::AlignedBox3d bbox;                  // world frame
  int on = 0;                                // Part id of the surface it stands on
};

struct Kitchen {
  TriangleMesh mesh;
  std::vector<Part> parts;                   // parts[i].id == i
  std::vector<Front> fronts;
  std::vector<Surface> surfaces;
  std::vector<PlacedObject> objects;
  Eigen::AlignedBox3d room;
  double cabinet_front_y = 0;                // the plane of the closed fronts
};

Kitchen buildKitchen(const KitchenParams& params);

}  // namespace kitchenmap::sim
