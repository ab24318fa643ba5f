#include "core/mesh/mesh_io.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/base/atomic_file.hpp"
#include "core/base/error.hpp"

namespace hemo::mesh {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string extension(const std::string& path) {
  auto dot = path.find_last_of('.');
  return dot == std::string::npos ? "" : lower(path.substr(dot + 1));
}

// Reads whitespace-separated tokens, skipping '#' comments, counting lines.
class Tokens {
 public:
  Tokens(std::istream& in, std::string path) : in_(in), path_(std::move(path)) {}
  bool next(std::string& token) {
    while (true) {
      while (pos_ < line_.size() && std::isspace(static_cast<unsigned char>(line_[pos_]))) ++pos_;
      if (pos_ < line_.size() && line_[pos_] != '#') break;
      if (!std::getline(in_, line_)) return false;
      ++lineNumber_;
      pos_ = 0;
    }
    size_t end = pos_;
    while (end < line_.size() && !std::isspace(static_cast<unsigned char>(line_[end]))) ++end;
    token = line_.substr(pos_, end - pos_);
    pos_ = end;
    return true;
  }
  std::string where() const { return message(path_, ":", lineNumber_); }
  std::string expect(const char* what) {
    std::string t;
    if (!next(t)) fail(path_, ": unexpected end of file after line ", lineNumber_, " (expected ", what, ")");
    return t;
  }
  double number(const char* what) {
    std::string t = expect(what);
    char* end = nullptr;
    double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0') fail(where(), ": expected ", what, ", got '", t, "'");
    return v;
  }
  long long integer(const char* what) {
    std::string t = expect(what);
    char* end = nullptr;
    long long v = std::strtoll(t.c_str(), &end, 10);
    if (end == t.c_str() || *end != '\0') fail(where(), ": expected ", what, " (an integer), got '", t, "'");
    return v;
  }

 private:
  std::istream& in_;
  std::string path_, line_;
  size_t pos_ = 0;
  int lineNumber_ = 0;
};

TriangleMesh validated(const std::string& path, std::vector<Vec3> v, std::vector<std::array<int, 3>> t) {
  try {
    return TriangleMesh(std::move(v), std::move(t));
  } catch (const Error& e) {
    fail(path, ": ", e.what());
  }
}

std::ifstream openInput(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open mesh file '", path, "'");
  return in;
}

}  // namespace

TriangleMesh readOff(const std::string& path) {
  std::ifstream in = openInput(path);
  Tokens tok(in, path);
  std::string head = tok.expect("the OFF header");
  if (head != "OFF") fail(tok.where(), ": not an OFF file (first word '", head, "', expected 'OFF')");
  long long nv = tok.integer("the vertex count"), nf = tok.integer("the face count");
  tok.integer("the edge count");
  if (nv < 0 || nf < 0 || nv > 100000000 || nf > 200000000)
    fail(tok.where(), ": implausible counts (", nv, " vertices, ", nf, " faces)");
  std::vector<Vec3> v(nv);
  for (long long i = 0; i < nv; ++i)
    for (int a = 0; a < 3; ++a) v[i][a] = tok.number("a vertex coordinate");
  std::vector<std::array<int, 3>> t(nf);
  for (long long f = 0; f < nf; ++f) {
    long long k = tok.integer("a face's vertex count");
    if (k != 3) fail(tok.where(), ": face ", f, " has ", k, " vertices; only triangles are supported");
    for (int a = 0; a < 3; ++a) {
      long long idx = tok.integer("a vertex index");
      if (idx < 0 || idx >= nv) fail(tok.where(), ": face ", f, " refers to vertex ", idx, " of ", nv);
      t[f][a] = static_cast<int>(idx);
    }
  }
  return validated(path, std::move(v), std::move(t));
}

namespace {

enum class Scalar { I8, U8, I16, U16, I32, U32, F32, F64 };

Scalar scalarType(const std::string& name, const std::string& where) {
  static const std::pair<const char*, Scalar> names[] = {
      {"char", Scalar::I8},    {"int8", Scalar::I8},     {"uchar", Scalar::U8},   {"uint8", Scalar::U8},
      {"short", Scalar::I16},  {"int16", Scalar::I16},   {"ushort", Scalar::U16}, {"uint16", Scalar::U16},
      {"int", Scalar::I32},    {"int32", Scalar::I32},   {"uint", Scalar::U32},   {"uint32", Scalar::U32},
      {"float", Scalar::F32},  {"float32", Scalar::F32}, {"double", Scalar::F64}, {"float64", Scalar::F64}};
  for (auto& [n, s] : names)
    if (name == n) return s;
  fail(where, ": unknown PLY property type '", name, "'");
}

int scalarSize(Scalar s) {
  switch (s) {
    case Scalar::I8: case Scalar::U8: return 1;
    case Scalar::I16: case Scalar::U16: return 2;
    case Scalar::I32: case Scalar::U32: case Scalar::F32: return 4;
    default: return 8;
  }
}

struct Property {
  std::string name;
  bool list = false;
  Scalar count = Scalar::U8, value = Scalar::F32;
};
struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
};

// Reads one scalar from the body, ASCII or binary.
class PlyBody {
 public:
  PlyBody(std::istream& in, std::string path, int format, int line)
      : in_(in), path_(std::move(path)), format_(format), line_(line) {}
  double read(Scalar s) {
    if (format_ == 0) {
      std::string token;
      while (true) {
        if (pos_ >= text_.size() || textDone_) {
          if (!std::getline(in_, text_)) fail(path_, ": unexpected end of file after line ", line_, " (truncated data)");
          ++line_;
          pos_ = 0;
          textDone_ = false;
        }
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
        if (pos_ < text_.size()) break;
        textDone_ = true;
      }
      size_t end = pos_;
      while (end < text_.size() && !std::isspace(static_cast<unsigned char>(text_[end]))) ++end;
      token = text_.substr(pos_, end - pos_);
      pos_ = end;
      char* stop = nullptr;
      double v = std::strtod(token.c_str(), &stop);
      if (*stop != '\0') fail(path_, ":", line_, ": expected a number, got '", token, "'");
      return v;
    }
    unsigned char b[8];
    const int n = scalarSize(s);
    const std::streamoff at = in_.tellg();
    if (!in_.read(reinterpret_cast<char*>(b), n))
      fail(path_, ": unexpected end of file at byte ", at, " (truncated binary data)");
    if (format_ == 2) std::reverse(b, b + n);  // big endian on this little-endian machine
    switch (s) {
      case Scalar::I8: return static_cast<int8_t>(b[0]);
      case Scalar::U8: return b[0];
      case Scalar::I16: { int16_t x; std::memcpy(&x, b, 2); return x; }
      case Scalar::U16: { uint16_t x; std::memcpy(&x, b, 2); return x; }
      case Scalar::I32: { int32_t x; std::memcpy(&x, b, 4); return x; }
      case Scalar::U32: { uint32_t x; std::memcpy(&x, b, 4); return x; }
      case Scalar::F32: { float x; std::memcpy(&x, b, 4); return x; }
      default: { double x; std::memcpy(&x, b, 8); return x; }
    }
  }
  std::string where() const {
    return format_ == 0 ? message(path_, ":", line_) : message(path_, ": byte ", static_cast<long long>(in_.tellg()));
  }

 private:
  std::istream& in_;
  std::string path_, text_;
  int format_, line_;
  size_t pos_ = 0;
  bool textDone_ = true;
};

}  // namespace

// The PLY header after its first line: the format (0 ascii, 1 little-endian, 2 big-endian) and
// the elements with their properties. `nextLine` reads the next header line into `line`.
template <typename NextLine>
int readPlyHeader(const std::string& path, std::string& line, int& lineNumber, NextLine nextLine,
                  std::vector<Element>& elements) {
  int format = -1;
  while (true) {
    nextLine();
    std::istringstream words(line);
    std::string word;
    words >> word;
    const std::string where = message(path, ":", lineNumber);
    if (word == "end_header") break;
    if (word == "comment" || word == "obj_info" || word.empty()) continue;
    if (word == "format") {
      std::string f;
      words >> f;
      format = f == "ascii" ? 0 : f == "binary_little_endian" ? 1 : f == "binary_big_endian" ? 2 : -2;
      if (format == -2) fail(where, ": unknown PLY format '", f, "'");
    } else if (word == "element") {
      Element e;
      if (!(words >> e.name >> e.count) || e.count < 0) fail(where, ": malformed element line");
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) fail(where, ": property before any element");
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string countType, valueType;
        words >> countType >> valueType;
        p.list = true;
        p.count = scalarType(countType, where);
        p.value = scalarType(valueType, where);
      } else {
        p.value = scalarType(type, where);
      }
      if (!(words >> p.name)) fail(where, ": property without a name");
      elements.back().properties.push_back(p);
    } else {
      fail(where, ": unknown PLY header keyword '", word, "'");
    }
  }
  return format;
}

TriangleMesh readPly(const std::string& path) {
  std::ifstream in = openInput(path);
  std::string line;
  int lineNumber = 0;
  auto nextLine = [&]() {
    if (!std::getline(in, line)) fail(path, ": unexpected end of file in the PLY header after line ", lineNumber);
    ++lineNumber;
    if (!line.empty() && line.back() == '\r') line.pop_back();
  };
  nextLine();
  if (line != "ply") fail(path, ":1: not a PLY file (first line '", line.substr(0, 20), "', expected 'ply')");
  std::vector<Element> elements;
  const int format = readPlyHeader(path, line, lineNumber, nextLine, elements);
  if (format < 0) fail(path, ": the PLY header has no format line");
  PlyBody body(in, path, format, lineNumber);
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  bool sawVertices = false, sawFaces = false;
  for (const Element& e : elements) {
    const bool isVertex = e.name == "vertex", isFace = e.name == "face";
    int xyz[3] = {-1, -1, -1}, indices = -1;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const auto& p = e.properties[k];
      if (isVertex && !p.list && (p.name == "x" || p.name == "y" || p.name == "z")) xyz[p.name[0] - 'x'] = static_cast<int>(k);
      if (isFace && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = static_cast<int>(k);
    }
    if (isVertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)) fail(path, ": the vertex element lacks x, y or z");
    if (isFace && indices < 0) fail(path, ": the face element lacks a vertex_indices list");
    if (isVertex) v.resize(e.count), sawVertices = true;
    if (isFace) t.resize(e.count), sawFaces = true;
    for (long long i = 0; i < e.count; ++i)
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const auto& p = e.properties[k];
        if (!p.list) {
          double value = body.read(p.value);
          for (int a = 0; a < 3; ++a)
            if (isVertex && xyz[a] == static_cast<int>(k)) v[i][a] = value;
          continue;
        }
        double n = body.read(p.count);
        if (n < 0 || n > 1000) fail(body.where(), ": implausible list length ", n);
        if (isFace && static_cast<int>(k) == indices && n != 3)
          fail(body.where(), ": face ", i, " has ", n, " vertices; only triangles are supported");
        for (int m = 0; m < static_cast<int>(n); ++m) {
          double idx = body.read(p.value);
          if (isFace && static_cast<int>(k) == indices) {
            if (idx < 0 || idx >= static_cast<double>(v.size()))
              fail(body.where(), ": face ", i, " refers to vertex ", idx, " of ", v.size());
            t[i][m] = static_cast<int>(idx);
          }
        }
      }
  }
  if (!sawVertices || !sawFaces) fail(path, ": the PLY file needs a vertex and a face element");
  return validated(path, std::move(v), std::move(t));
}

void writeOff(const TriangleMesh& m, const std::string& path) {
  AtomicFile file(path);
  auto& out = file.stream();
  out << "OFF\n" << m.vertexCount() << ' ' << m.triangleCount() << ' ' << m.edgeCount() << '\n'
      << std::setprecision(17);
  for (const auto& x : m.vertices()) out << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  for (const auto& t : m.triangles()) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  file.commit();
}

void writePly(const TriangleMesh& m, const std::string& path) {
  AtomicFile file(path);
  auto& out = file.stream();
  out << "ply\nformat ascii 1.0\ncomment written by hemodpd\nelement vertex " << m.vertexCount()
      << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
      << m.triangleCount() << "\nproperty list uchar int vertex_indices\nend_header\n"
      << std::setprecision(17);
  for (const auto& x : m.vertices()) out << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  for (const auto& t : m.triangles()) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  file.commit();
}

TriangleMesh loadMesh(const std::string& path) {
  std::string ext = extension(path);
  if (ext == "off") return readOff(path);
  if (ext == "ply") return readPly(path);
  fail("mesh file '", path, "': unknown extension '", ext, "' (use .off or .ply)");
}

void saveMesh(const TriangleMesh& m, const std::string& path) {
  std::string ext = extension(path);
  if (ext == "off") return writeOff(m, path);
  if (ext == "ply") return writePly(m, path);
  fail("mesh file '", path, "': unknown extension '", ext, "' (use .off or .ply)");
}

}  // namespace hemo::mesh
