#include "core/base/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/base/error.hpp"

namespace hemo {

namespace {

void ensureParentFolder(const std::string& path) {
  if (path.empty()) fail("cannot write a file with an empty name");
  std::filesystem::path p(path);
  if (p.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(p.parent_path(), ec);
    if (ec) fail("cannot create folder '", p.parent_path().string(), "': ", ec.message());
  }
}

std::string temporaryName(const std::string& path, const std::string& suffix) {
  return path + ".tmp." + std::to_string(::getpid()) + suffix;
}

// Flushes a file's data (or a folder's entries) to the disk, so that a crash or a power cut
// after the rename keeps either the old file or the whole new one.
bool syncToDisk(const std::string& path, bool folder) {
  const int fd = ::open(path.c_str(), folder ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

std::string parentFolder(const std::string& path) {
  std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

// The temporary file to disk, renamed over the target, and the folder's entry to disk.
void syncAndRename(const std::string& tmp, const std::string& path) {
  if (!syncToDisk(tmp, false)) {
    std::remove(tmp.c_str());
    fail("writing '", path, "' failed: its data could not be flushed to the disk");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    fail("cannot rename '", tmp, "' to '", path, "'");
  }
  syncToDisk(parentFolder(path), true);  // best effort: some file systems refuse a folder fsync
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  ensureParentFolder(path_);
  tmp_ = temporaryName(path_, "");
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) fail("cannot open '", tmp_, "' for writing");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) fail("writing '", path_, "' failed (disk full?)");
  committed_ = true;  // syncAndRename removes the temporary itself if it fails
  syncAndRename(tmp_, path_);
}

void writeThroughTemporary(const std::string& path,
                           const std::function<void(const std::string&)>& write,
                           const std::string& suffix) {
  ensureParentFolder(path);
  const std::string tmp = temporaryName(path, suffix);
  try {
    write(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  syncAndRename(tmp, path);
}

}  // namespace hemo
