#pragma once
// Config files for --config in JSON, one object per subcommand ({"map": {"model-voxel": 0.005}}),
// beside CLI11's TOML/INI ([map] then model-voxel = 0.005): a file whose first character is '{'
// is read as JSON. --print-config writes the JSON form, which --config reads back.
#include <istream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace kitchenmap::app {

class JsonOrTomlConfig : public CLI::Config {
 public:
  std::string to_config(const CLI::App* app, bool default_also, bool write_description, std::string prefix) const override;
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override;
};

}  // namespace kitchenmap::app
