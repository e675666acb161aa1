#include "swarmsweep/config/file_check.hpp"

#include <filesystem>
#include <system_error>

namespace swarmsweep::config {

std::string regular_file_problem(const std::string& path) {
  std::error_code error;
  const auto type = std::filesystem::status(path, error).type();
  if (type == std::filesystem::file_type::regular) return "";
  if (type == std::filesystem::file_type::not_found) return "no such file: '" + path + "'";
  if (error) return "cannot read '" + path + "': " + error.message();
  return "'" + path + "' is not a regular file";
}

}  // namespace swarmsweep::config
