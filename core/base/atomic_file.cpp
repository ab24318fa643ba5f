#include "core/base/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/base/error.hpp"

namespace hemo {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) fail("cannot write a file with an empty name");
  std::filesystem::path p(path_);
  if (p.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(p.parent_path(), ec);
    if (ec) fail("cannot create folder '", p.parent_path().string(), "': ", ec.message());
  }
  tmp_ = path_ + ".tmp." + std::to_string(::getpid());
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

}  // namespace hemo
