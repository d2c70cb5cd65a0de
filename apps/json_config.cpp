#include "apps/json_config.h"

#include <cstdlib>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

namespace kitchenmap::app {
namespace {

// A config value as CLI11 hands it over (text) turned into JSON's own type where it is one; a
// vector's default comes as one "[a,b,c]".
nlohmann::json typed(const std::string& text) {
  if (text.size() >= 2 && text.front() == '[' && text.back() == ']') {
    nlohmann::json list = nlohmann::json::array();
    std::istringstream items(text.substr(1, text.size() - 2));
    for (std::string item; std::getline(items, item, ',');) list.push_back(typed(item));
    return list;
  }
  if (text == "true") return true;
  if (text == "false") return false;
  char* end = nullptr;
  const long long integer = std::strtoll(text.c_str(), &end, 10);
  if (!text.empty() && *end == '\0') return integer;
  const double number = std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0') return number;
  return text;
}

std::string untyped(const nlohmann::json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}

void collect(const nlohmann::json& object, std::vector<std::string>& parents, std::vector<CLI::ConfigItem>& out) {
  for (const auto& [key, value] : object.items()) {
    if (value.is_object()) {
      parents.push_back(key);
      collect(value, parents, out);
      parents.pop_back();
      continue;
    }
    CLI::ConfigItem item;
    item.parents = parents;
    item.name = key;
    if (value.is_array()) {
      for (const auto& v : value) item.inputs.push_back(untyped(v));
    } else {
      item.inputs.push_back(untyped(value));
    }
    out.push_back(item);
  }
}

}  // namespace

// CLI11 decides which options belong in the config (its TOML writer); its items are then
// nested by subcommand into one JSON object.
std::string JsonOrTomlConfig::to_config(const CLI::App* app, bool default_also, bool, std::string prefix) const {
  std::istringstream toml(CLI::ConfigTOML().to_config(app, default_also, false, prefix));
  nlohmann::json out = nlohmann::json::object();
  for (const CLI::ConfigItem& item : CLI::ConfigTOML().from_config(toml)) {
    if (item.name == "++" || item.name == "--") continue;
    nlohmann::json* section = &out;
    for (const std::string& parent : item.parents) section = &(*section)[parent];
    nlohmann::json value;
    if (item.inputs.size() == 1) {
      value = typed(item.inputs[0]);
    } else {
      value = nlohmann::json::array();
      for (const std::string& input : item.inputs) value.push_back(typed(input));
    }
    (*section)[item.name] = value;
  }
  return out.dump(2) + "\n";
}

std::vector<CLI::ConfigItem> JsonOrTomlConfig::from_config(std::istream& input) const {
  const std::string text((std::istreambuf_iterator<char>(input)), std::istreambuf_iterator<char>());
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] != '{') {
    std::istringstream toml(text);
    return CLI::ConfigTOML().from_config(toml);
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw CLI::ConfigError(std::string("not valid JSON: ") + e.what());
  }
  std::vector<std::string> parents;
  std::vector<CLI::ConfigItem> items;
  collect(j, parents, items);
  return items;
}

}  // namespace kitchenmap::app
