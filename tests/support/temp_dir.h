// A fresh private directory under the system's temporary directory, removed with everything in
// it when the object goes away (tests that need files: trial databases, data directories).
#pragma once

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace safefall::testing {

class TempDir {
 public:
  // `prefix` names the directory (prefix-XXXXXX) so that a leftover one says which test made it.
  // Throws (the test fails) if it cannot be made: never a path at the filesystem root.
  explicit TempDir(const std::string& prefix = "safefall-test") {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    if (mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot make " + pattern + ": " + std::strerror(errno));
    }
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace safefall::testing
