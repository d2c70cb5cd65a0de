#pragma once
// The semantic object map as JSON (formats.md section 2): the furniture (tables and counters,
// cupboard and drawer fronts with their handles and articulation, obstacles), the objects on the
// tables and one region holding them, with the provenance of the run.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "segmentation/environment.h"

namespace kitchenmap {

struct MapProvenance {
  std::string session;            // the input as the user named it
  std::uint64_t seed = 1;
  nlohmann::json config = nlohmann::json::object();  // the effective parameters
};

// A complete section-2 document with one region ("scans" empty, objects of class "unknown").
// Furniture ids: tables and counters first (f0...), then shelves, then fronts, then obstacles;
// objects o0...; an object's "on" names its table. The region's axes run along and across its
// largest wall.
nlohmann::json environmentDocument(const EnvironmentModel& model, const MapProvenance& provenance);

}  // namespace kitchenmap
