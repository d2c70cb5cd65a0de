#pragma once
// Procedural kitchenware, for the simulated kitchens and for training a classifier without
// downloads: boxes of all proportions, short and tall cans, round and flattened (squeeze) bottles
// with shoulders and necks, bowls, mugs (with and without handles, straight or tapered), round and
// square plates and saucers, each with randomised dimensions within the range of real kitchenware,
// standing on z = 0, in metres. Vessels are open and have walls (a bowl is a bowl seen from above,
// not a cone).
#include <string>
#include <vector>

#include "core/random.h"
#include "simulation/mesh.h"

namespace kitchenmap::sim {

// box, can, bottle, bowl, mug, plate
const std::vector<std::string>& defaultClasses();

// A random member of the class. InputError for a class it cannot make.
TriangleMesh makeKitchenware(const std::string& cls, Random& random);

// A surface of revolution about z: the profile's (radius, height) points joined in order, turned
// through `segments` steps. An open vessel's profile runs up the outside and back down the inside.
TriangleMesh lathe(const std::vector<Eigen::Vector2d>& profile, int segments = 32);

}  // namespace kitchenmap::sim
