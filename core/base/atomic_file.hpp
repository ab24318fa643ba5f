#pragma once
// Writes a file under a temporary name in the same folder and renames it into place, so a
// reader never sees half a file and a failed write never destroys the previous one.
#include <fstream>
#include <functional>
#include <string>

namespace hemo {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // creates missing parent folders
  ~AtomicFile();                          // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  const std::string& temporaryPath() const { return tmp_; }
  // Flushes, checks for write errors and renames over the final path.
  void commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// For writers that must be handed a file name (VTK, HDF5, ffmpeg): creates missing parent
// folders, calls write(temporary name) and renames the result over `path`; the temporary file is
// removed when write throws or the rename fails. `suffix` keeps an extension a writer needs.
void writeThroughTemporary(const std::string& path,
                           const std::function<void(const std::string& temporary)>& write,
                           const std::string& suffix = "");

}  // namespace hemo
