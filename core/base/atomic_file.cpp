#include "core/base/atomic_file.hpp"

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
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    fail("cannot rename '", tmp_, "' to '", path_, "'");
  committed_ = true;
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
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    fail("cannot rename '", tmp, "' to '", path, "'");
  }
}

}  // namespace hemo
