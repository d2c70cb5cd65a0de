#pragma once
// Reading and checking semantic maps against their contract (formats.md section 2, JSON Schema in
// docs/schema/semantic_map.schema.json): the map job checks every map before writing it, and
// readers get a clear error for a malformed file instead of a half-read map.
#include <string>

#include <nlohmann/json.hpp>

namespace kitchenmap {

// InputError naming `source` and where in the document the first violation is.
void checkSemanticMap(const nlohmann::json& map, const std::string& source);

// For writers: the same check, a violation being a bug of the writer (std::logic_error).
void requireValidMap(const nlohmann::json& map, const std::string& name);

// Reads and checks a semantic_map.json (or segments.json).
nlohmann::json readSemanticMap(const std::string& path);

}  // namespace kitchenmap
