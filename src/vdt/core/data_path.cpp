#include "vdt/core/data_path.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>

#include "vdt/core/error.hpp"

namespace vdt {

namespace {
// Longest robot name accepted in a file [characters].
constexpr size_t kMaxRobotNameLength = 64;
}  // namespace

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
  return bundled_robot_path(name_or_path);
}

std::vector<std::string> bundled_robot_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(data_dir() + "/robots", ec))
    if (e.path().extension() == ".json")
      names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string bundled_robot_path(const std::string& name) {
  const bool valid = !name.empty() && name.size() <= kMaxRobotNameLength &&
                     std::all_of(name.begin(), name.end(), [](char c) {
                       return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
                     });
  const std::vector<std::string> names = bundled_robot_names();
  if (valid && std::find(names.begin(), names.end(), name) != names.end())
    return data_dir() + "/robots/" + name + ".json";
  std::string list;
  for (const std::string& n : names)
    list += (list.empty() ? "\"" : ", \"") + n + "\"";
  throw InputError({}, "unknown robot \"" + name + "\" (bundled: " + list +
                           "; a description elsewhere needs --robot PATH)");
}

}  // namespace vdt
