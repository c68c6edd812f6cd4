#include "vdt/core/data_path.hpp"

#include <cstdlib>

namespace vdt {

std::string data_dir() {
  if (const char* env = std::getenv("VDT_DATA_DIR"); env && *env)
    return env;
  return VDT_SOURCE_DATA_DIR;
}

std::string resolve_robot_path(const std::string& name_or_path) {
  const bool is_path =
      name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".json") == 0);
  if (is_path)
    return name_or_path;
  return data_dir() + "/robots/" + name_or_path + ".json";
}

}  // namespace vdt
