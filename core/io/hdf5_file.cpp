#include "core/io/hdf5_file.hpp"

#include <filesystem>

namespace hemo::io::h5 {

namespace {

uint64_t fnv1a(uint64_t h, const void* data, size_t n) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

struct DigestWalk {
  std::string group;
  const char* skip;
  uint64_t sum = 0;
  std::string error;
};

herr_t digestAttribute(hid_t location, const char* name, const H5A_info_t*, void* data) {
  auto& walk = *static_cast<DigestWalk*>(data);
  if (walk.skip && std::strcmp(name, walk.skip) == 0) return 0;
  Handle attr(H5Aopen(location, name, H5P_DEFAULT), H5Aclose);
  if (attr.id < 0) return -1;
  Handle type(H5Aget_type(attr.id), H5Tclose);
  Handle space(H5Aget_space(attr.id), H5Sclose);
  const hssize_t points = H5Sget_simple_extent_npoints(space.id);
  const size_t size = H5Tget_size(type.id);
  if (type.id < 0 || points < 0 || size == 0 || double(points) * double(size) > double(1 << 20)) {
    walk.error = std::string("attribute '") + name + "' is malformed";
    return -1;
  }
  std::vector<unsigned char> bytes(size_t(points) * size);
  if (!bytes.empty() && H5Aread(attr.id, type.id, bytes.data()) < 0) {
    walk.error = std::string("attribute '") + name + "' cannot be read";
    return -1;
  }
  uint64_t h = 1469598103934665603ull;
  h = fnv1a(h, walk.group.data(), walk.group.size() + 1);
  h = fnv1a(h, name, std::strlen(name) + 1);
  h = fnv1a(h, bytes.data(), bytes.size());
  walk.sum += h;
  return 0;
}

}  // namespace

uint64_t attributeDigest(const Where& w, hid_t file, const std::vector<std::string>& groups,
                         const char* skip) {
  uint64_t sum = 0;
  for (size_t g = 0; g < groups.size(); ++g) {
    if (groups[g] != "/" && H5Lexists(file, groups[g].c_str(), H5P_DEFAULT) <= 0) continue;
    Handle group(H5Gopen2(file, groups[g].c_str(), H5P_DEFAULT), H5Gclose);
    if (group.id < 0)
      fail(w.path, ": not a valid ", w.kind, " (unreadable group '", groups[g], "')");
    DigestWalk walk{groups[g], g == 0 ? skip : nullptr, 0, {}};
    hsize_t at = 0;
    if (H5Aiterate2(group.id, H5_INDEX_NAME, H5_ITER_NATIVE, &at, digestAttribute, &walk) < 0)
      fail(w.path, ": not a valid ", w.kind, " (",
           walk.error.empty() ? "unreadable attributes in '" + groups[g] + "'" : walk.error, ")");
    sum += walk.sum;
  }
  return sum;
}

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
