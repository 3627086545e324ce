#pragma once
// A folder of one's own for a test's files.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace test_support {

/// A new, empty folder under the system temp dir, named after the running test and unique to this object
/// (cubepack-SUITE.TEST-XXXXXX). It is removed with the object unless the test has failed or the environment
/// variable CUBEPACK_KEEP_TEST_FILES is set: then it stays, and its path is printed.
class TempFolder {
 public:
  TempFolder() {
    std::string name = "cubepack";
    if (const auto* info = testing::UnitTest::GetInstance()->current_test_info())
      name += std::string("-") + info->test_suite_name() + "." + info->name();
    for (char& c : name)
      if (c == '/') c = '_';  // parameterised tests' names
    std::string pattern = (std::filesystem::temp_directory_path() / (name + "-XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      ADD_FAILURE() << "cannot make a folder like " << pattern;
      return;
    }
    path_ = pattern;
  }
  ~TempFolder() {
    if (path_.empty()) return;
    if (testing::Test::HasFailure() || std::getenv("CUBEPACK_KEEP_TEST_FILES") != nullptr) {
      std::fprintf(stderr, "test files kept in %s\n", path_.c_str());
      return;
    }
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// A fixture whose tests each have their own TempFolder, dir_.
class TempFolderTest : public testing::Test {
 protected:
  TempFolder folder_;
  const std::filesystem::path dir_ = folder_.path();
};

}  // namespace test_support
