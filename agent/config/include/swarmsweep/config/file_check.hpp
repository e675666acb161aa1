#pragma once

#include <string>

namespace swarmsweep::config {

// Why `path` cannot be read as a file: "no such file: 'P'", "cannot read 'P': <why>" (a folder on
// the way that may not be entered, say) or "'P' is not a regular file" (a FIFO would block a read
// for ever, a folder fails it); "" for a regular file.
std::string regular_file_problem(const std::string& path);

}  // namespace swarmsweep::config
