#pragma once

#include <stdexcept>

namespace swarmsweep::config {

// Bad configuration or command-line input: one line that names the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace swarmsweep::config
