#include "core/json_file.h"

#include <fstream>

#include "core/errors.h"

namespace kitchenmap {

nlohmann::json readJsonObject(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) throw InputError(path, "must hold a JSON object");
  return j;
}

}  // namespace kitchenmap
