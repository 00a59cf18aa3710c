// A temporary folder for one test, removed with everything in it when the test ends.
#pragma once

#include <string>

namespace nps::testing {

class TempFolder {
 public:
  TempFolder();
  ~TempFolder();
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  const std::string& path() const { return path_; }
  // The path of 'name' inside the folder.
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  // Writes 'bytes' to 'name' inside the folder and returns its path.
  std::string write(const std::string& name, const std::string& bytes) const;

 private:
  std::string path_;
};

}  // namespace nps::testing
