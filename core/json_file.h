#pragma once
// JSON documents read from files, with errors that name the file.
#include <string>

#include <nlohmann/json.hpp>

namespace kitchenmap {

// InputError naming `path` when it cannot be read, is not valid JSON or holds no JSON object.
nlohmann::json readJsonObject(const std::string& path);

}  // namespace kitchenmap
