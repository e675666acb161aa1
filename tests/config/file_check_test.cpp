// What --config and load_scenario say of a path that is not a readable file (config/file_check.hpp).
#include "swarmsweep/config/file_check.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace swarmsweep::config {
namespace {

struct Folder {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("file_check_test." + std::to_string(getpid()));
  Folder() { std::filesystem::create_directories(path); }
  ~Folder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

TEST(RegularFileProblem, ARegularFileHasNone) {
  Folder f;
  const auto file = f.path / "s.yaml";
  std::ofstream(file) << "agents: 3\n";
  EXPECT_EQ(regular_file_problem(file.string()), "");
}

TEST(RegularFileProblem, NamesAMissingFileAFolderAndAFifo) {
  Folder f;
  const std::string missing = (f.path / "missing.yaml").string();
  EXPECT_EQ(regular_file_problem(missing), "no such file: '" + missing + "'");
  EXPECT_EQ(regular_file_problem(f.path.string()), "'" + f.path.string() + "' is not a regular file");
  const auto fifo = f.path / "fifo.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(regular_file_problem(fifo.string()), "'" + fifo.string() + "' is not a regular file");
}

TEST(RegularFileProblem, ALinkThatLeadsNowhereIsUnreadableWithTheReason) {
  Folder f;
  // A link to itself: the kernel answers ELOOP, an error other than "not found" (as a folder on
  // the way that may not be entered is, which root, who runs CI, cannot be shown).
  const auto loop = f.path / "loop.yaml";
  std::filesystem::create_symlink(loop, loop);
  const std::string problem = regular_file_problem(loop.string());
  EXPECT_EQ(problem.rfind("cannot read '" + loop.string() + "': ", 0), 0u) << problem;
  EXPECT_GT(problem.size(), ("cannot read '" + loop.string() + "': ").size()) << "no reason given";
}

}  // namespace
}  // namespace swarmsweep::config
