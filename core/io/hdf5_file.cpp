#include "core/io/hdf5_file.hpp"

#include <filesystem>

namespace hemo::io::h5 {

hid_t openForReading(const Where& w) {
  quietErrors();
  const char* article = (!w.kind.empty() && std::string("aeiou").find(w.kind[0]) != std::string::npos) ? "an" : "a";
  if (!std::filesystem::exists(w.path)) fail("no ", w.kind, " file '", w.path, "'");
  if (H5Fis_hdf5(w.path.c_str()) <= 0) fail(w.path, ": not an HDF5 file, or truncated or corrupted");
  hid_t file = H5Fopen(w.path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) fail(w.path, ": cannot open (truncated or corrupted?)");
  Handle guard(file, H5Fclose);
  Handle root(H5Gopen2(file, "/", H5P_DEFAULT), H5Gclose);
  if (root.id < 0 || H5Aexists(root.id, "hemodpd") <= 0 || readText(w, root.id, "hemodpd") != w.kind)
    fail(w.path, ": an HDF5 file, but not ", article, " hemodpd ", w.kind);
  guard.id = -1;  // handed to the caller
  return file;
}

}  // namespace hemo::io::h5
