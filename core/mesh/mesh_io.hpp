#pragma once
// Reading and writing meshes: OFF (ASCII) and PLY (ASCII and binary little/big endian).
// A malformed file gets an error naming the file and the line (or byte) where it broke.
#include <string>

#include "core/mesh/triangle_mesh.hpp"

namespace hemo::mesh {

TriangleMesh readOff(const std::string& path);
TriangleMesh readPly(const std::string& path);
void writeOff(const TriangleMesh& mesh, const std::string& path);
void writePly(const TriangleMesh& mesh, const std::string& path);

// By extension (.off or .ply, any case).
TriangleMesh loadMesh(const std::string& path);
void saveMesh(const TriangleMesh& mesh, const std::string& path);

}  // namespace hemo::mesh
