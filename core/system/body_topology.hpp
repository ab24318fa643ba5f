#pragma once
// The bodies (cells) that particles belong to, as pair forces need them: for each body the id
// of its vertex 0 and its mesh's edges, so that a force can tell whether two vertices of one
// cell share an edge (the contact force within a cell leaves those pairs to the membrane).
#include <cstdint>
#include <vector>

namespace hemo::system {

struct BodyTopology {
  // a mesh's edges as rows of neighbours: local vertex v's are neighbours[start[v]..start[v+1])
  struct Mesh {
    std::vector<uint32_t> start, neighbours;
  };
  std::vector<Mesh> meshes;
  std::vector<uint32_t> firstId;  // per body
  std::vector<uint32_t> mesh;     // per body: its index in meshes

  // Whether the vertices of body `body` with particle ids a and b share an edge.
  bool shareEdge(int32_t body, uint32_t a, uint32_t b) const {
    const Mesh& m = meshes[mesh[body]];
    const uint32_t la = a - firstId[body], lb = b - firstId[body];
    if (la + 1 >= m.start.size()) return false;
    for (uint32_t k = m.start[la]; k < m.start[la + 1]; ++k)
      if (m.neighbours[k] == lb) return true;
    return false;
  }
};

}  // namespace hemo::system
