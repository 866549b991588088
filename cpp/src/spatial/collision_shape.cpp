#include "zpm/spatial/collision_shape.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace zpm {

namespace {

// Vertices shared between facets are merged (STL stores each facet's three).
struct MeshBuilder {
  Eigen::Vector3d scale;
  TriangleMesh mesh;
  std::map<std::array<double, 3>, int> index;

  int vertex(const Eigen::Vector3d& v) {
    const Eigen::Vector3d s = v.cwiseProduct(scale);
    const auto [it, added] = index.emplace(std::array<double, 3>{s.x(), s.y(), s.z()}, static_cast<int>(mesh.vertices.size()));
    if (added) mesh.vertices.push_back(s);
    return it->second;
  }
  void facet(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const int i = vertex(a), j = vertex(b), k = vertex(c);  // in this order: vertices numbered as they appear
    mesh.triangles.emplace_back(i, j, k);
  }
};

bool parse_ascii(const std::string& text, MeshBuilder& builder) {
  std::istringstream in(text);
  std::string word;
  std::vector<Eigen::Vector3d> corners;
  while (in >> word) {
    if (word != "vertex") continue;
    Eigen::Vector3d v;
    if (!(in >> v.x() >> v.y() >> v.z())) return false;
    corners.push_back(v);
    if (corners.size() == 3) {
      builder.facet(corners[0], corners[1], corners[2]);
      corners.clear();
    }
  }
  return corners.empty() && !builder.mesh.triangles.empty();
}

}  // namespace

TriangleMesh load_stl(const std::string& path, const Eigen::Vector3d& scale) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::invalid_argument("mesh: cannot read '" + path + "'");
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  MeshBuilder builder{scale, {}, {}};
  // Binary: an 80-byte header, a facet count, 50 bytes per facet. An ASCII
  // file begins with "solid", but so do some binary ones: the size decides.
  if (bytes.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50 * static_cast<std::size_t>(count) && count > 0) {
      for (std::uint32_t f = 0; f < count; ++f) {
        float xyz[9];
        std::memcpy(xyz, bytes.data() + 84 + 50 * static_cast<std::size_t>(f) + 12, sizeof(xyz));
        auto corner = [&](int k) { return Eigen::Vector3d(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]); };
        builder.facet(corner(0), corner(1), corner(2));
      }
      return builder.mesh;
    }
  }
  if (bytes.compare(0, 5, "solid") == 0 && parse_ascii(bytes, builder)) return builder.mesh;
  throw std::invalid_argument("mesh: '" + path + "' is not an STL file");
}

TriangleMesh convex_hull(const TriangleMesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  if (n < 4) throw std::invalid_argument("mesh: a convex hull needs at least four vertices");
  std::vector<coordT> points(3 * n);
  for (std::size_t k = 0; k < n; ++k) Eigen::Map<Eigen::Vector3d>(points.data() + 3 * k) = mesh.vertices[k];
  qhT state;
  qhT* qh = &state;
  // qhull reports to stderr unless given a stream; its failures become the exception below.
  std::FILE* quiet = std::fopen("/dev/null", "w");
  qh_zero(qh, quiet);
  char options[] = "qhull Qt";  // triangulated facets
  const int failed = qh_new_qhull(qh, 3, static_cast<int>(n), points.data(), False, options, nullptr, quiet);
  TriangleMesh hull;
  if (!failed) {
    std::map<int, int> index;  // qhull point id -> hull vertex
    auto hull_index = [&](vertexT* v) {
      const int id = qh_pointid(qh, v->point);
      const auto [it, added] = index.emplace(id, static_cast<int>(hull.vertices.size()));
      if (added) hull.vertices.push_back(mesh.vertices[id]);
      return it->second;
    };
    facetT* facet;
    FORALLfacets {
      Eigen::Vector3i t;
      int k = 0;
      vertexT *vertex, **vertexp;  // the names FOREACHvertex_ uses
      FOREACHvertex_(facet->vertices) if (k < 3) t[k++] = hull_index(vertex);
      if (k != 3) continue;
      const Eigen::Vector3d normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      const Eigen::Vector3d& a = hull.vertices[t[0]];
      if ((hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a).dot(normal) < 0.0) std::swap(t[1], t[2]);
      hull.triangles.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int longs = 0, total = 0;
  qh_memfreeshort(qh, &longs, &total);
  if (quiet) std::fclose(quiet);
  if (failed || hull.triangles.size() < 4) throw std::invalid_argument("mesh: no convex hull (flat or degenerate)");
  return hull;
}

void check_shape(const CollisionShape& shape, const std::string& what) {
  const Eigen::Matrix3d& r = shape.placement.rotation;
  if (!shape.placement.matrix().allFinite() || (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      r.determinant() < 0.0)
    throw std::invalid_argument(what + ": placement must be a rigid transform");
  int sizes = 0;
  switch (shape.kind) {
    case CollisionShape::Kind::kSphere: sizes = 1; break;
    case CollisionShape::Kind::kBox: sizes = 3; break;
    case CollisionShape::Kind::kCylinder:
    case CollisionShape::Kind::kCapsule: sizes = 2; break;
    case CollisionShape::Kind::kMesh: sizes = 0; break;
  }
  for (int k = 0; k < sizes; ++k)
    if (!(shape.size[k] > 0.0) || !std::isfinite(shape.size[k])) throw std::invalid_argument(what + ": sizes must be positive");
  if (shape.kind == CollisionShape::Kind::kMesh) {
    if (!shape.mesh || shape.mesh->triangles.empty()) throw std::invalid_argument(what + ": mesh has no triangles");
    const int n = static_cast<int>(shape.mesh->vertices.size());
    for (const auto& t : shape.mesh->triangles)
      if (t.minCoeff() < 0 || t.maxCoeff() >= n) throw std::invalid_argument(what + ": mesh triangle index out of range");
    for (const auto& v : shape.mesh->vertices)
      if (!v.allFinite()) throw std::invalid_argument(what + ": mesh vertex not finite");
  }
}

}  // namespace zpm
