#pragma once
// Reading and writing triangle meshes: Wavefront OBJ (polygons of any size, v, v/vt, v//vn and
// v/vt/vn indices, negative indices), PLY (ascii or binary, any list of vertex indices), OFF and
// STL (ascii or binary). Polygons are split into triangles (fans). Object meshes come in any
// unit and up axis, so they can be normalised to stand on z = 0 in metres.
#include <string>

#include "simulation/mesh.h"

namespace kitchenmap::sim {

// The file's own coordinates. InputError naming the file when it cannot be read, is malformed,
// holds no faces or refers to missing vertices.
TriangleMesh readMesh(const std::string& path);

struct MeshNormalisation {
  enum class Up { Auto, Z, Y };
  Up up = Up::Auto;     // Auto: z when the model stands on z = 0, else y when it stands on y = 0, else z
  double scale = 0;     // metres per file unit; 0: guessed from the size (largest side > 2: cm, > 20: mm)
};

// Turns y-up models to z-up, scales to metres and moves the model to stand centred on z = 0.
void standUpright(TriangleMesh& mesh, const MeshNormalisation& how = {});

TriangleMesh readMeshStanding(const std::string& path, const MeshNormalisation& how = {});

// Whether the extension is one readMesh reads (.obj, .ply, .off, .stl, any case).
bool isMeshFile(const std::string& path);

// Binary little-endian PLY with vertices and triangles, written atomically.
void writePlyMesh(const std::string& path, const TriangleMesh& mesh);

}  // namespace kitchenmap::sim
