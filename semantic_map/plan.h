#pragma once
// The map seen from above, for people: tables, counters and shelves, each front with its class
// and how it opens (a drawer's pull, a door's swing), the objects with their class, and the
// sensor path; drawn once onto either an SVG or a PNG canvas.
#include <string>

#include <nlohmann/json.hpp>

namespace kitchenmap {

std::string planSvg(const nlohmann::json& map);
// The PNG file's bytes (8-bit RGB).
std::string planPng(const nlohmann::json& map);

}  // namespace kitchenmap
