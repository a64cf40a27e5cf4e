#include "legible/robot/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "legible/core/errors.hpp"

namespace legible {
namespace {

namespace fs = std::filesystem;

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open mesh file '" + path + "'");
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// Binary STL: 80-byte header, uint32 count, then 50 bytes per triangle. A file whose size
// matches that layout exactly is binary even if its header starts with "solid".
bool looksBinaryStl(const std::string& data) {
  if (data.size() < 84) return false;
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  return data.size() == 84 + 50ull * n;
}

void addTriangle(Mesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 const Eigen::Vector3d& c) {
  const int i = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(a);
  mesh.vertices.push_back(b);
  mesh.vertices.push_back(c);
  mesh.triangles.push_back({i, i + 1, i + 2});
}

void readBinaryStl(const std::string& data, Mesh& mesh) {
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  mesh.vertices.reserve(3 * n);
  mesh.triangles.reserve(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = data.data() + 84 + 50ull * t + 12;  // skip the normal
    Eigen::Vector3d v[3];
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, rec + 12 * k, 12);
      v[k] = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    }
    addTriangle(mesh, v[0], v[1], v[2]);
  }
}

void readAsciiStl(const std::string& data, const std::string& path, Mesh& mesh) {
  std::istringstream in(data);
  std::string word;
  std::vector<Eigen::Vector3d> facet;
  while (in >> word) {
    if (word == "vertex") {
      Eigen::Vector3d v;
      if (!(in >> v[0] >> v[1] >> v[2]))
        throw FileError("malformed vertex in ASCII STL '" + path + "'");
      facet.push_back(v);
    } else if (word == "endfacet") {
      if (facet.size() != 3)
        throw FileError("facet without exactly 3 vertices in ASCII STL '" + path + "'");
      addTriangle(mesh, facet[0], facet[1], facet[2]);
      facet.clear();
    }
  }
}

// OBJ: "v x y z" and "f a b c ..." (indices 1-based or negative, "a/t/n" forms allowed);
// polygons are fanned into triangles.
void readObj(const std::string& data, const std::string& path, Mesh& mesh) {
  std::istringstream in(data);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (tag == "v") {
      Eigen::Vector3d v;
      if (!(ls >> v[0] >> v[1] >> v[2]))
        throw FileError("malformed vertex on line " + std::to_string(line_no) + " of '" + path + "'");
      mesh.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string tok;
      while (ls >> tok) {
        const int raw = std::atoi(tok.substr(0, tok.find('/')).c_str());
        const int n = static_cast<int>(mesh.vertices.size());
        const int i = raw > 0 ? raw - 1 : n + raw;
        if (raw == 0 || i < 0 || i >= n)
          throw FileError("face index out of range on line " + std::to_string(line_no) + " of '" +
                          path + "'");
        idx.push_back(i);
      }
      for (std::size_t k = 2; k < idx.size(); ++k)
        mesh.triangles.push_back({idx[0], idx[k - 1], idx[k]});
    }
  }
}

}  // namespace

std::shared_ptr<Mesh> loadMesh(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".stl" && ext != ".obj")
    throw FileError("unsupported mesh format '" + ext + "' of '" + path + "' (expected .stl or .obj)");
  const std::string data = readAll(path);
  auto mesh = std::make_shared<Mesh>();
  if (ext == ".obj")
    readObj(data, path, *mesh);
  else if (looksBinaryStl(data))
    readBinaryStl(data, *mesh);
  else
    readAsciiStl(data, path, *mesh);
  if (mesh->triangles.empty()) throw FileError("mesh file '" + path + "' holds no triangles");
  for (const auto& v : mesh->vertices)
    if (!v.allFinite()) throw FileError("mesh file '" + path + "' has a non-finite vertex");
  return mesh;
}

std::string resolveMeshPath(const std::string& uri, const std::vector<std::string>& package_dirs,
                            const std::string& base_dir) {
  const std::string pkg = "package://";
  const std::string file = "file://";
  std::vector<fs::path> candidates;
  if (uri.compare(0, pkg.size(), pkg) == 0) {
    const std::string rest = uri.substr(pkg.size());
    const auto slash = rest.find('/');
    if (slash == std::string::npos || slash == 0)
      throw FileError("mesh reference '" + uri + "' must look like package://NAME/path");
    const std::string name = rest.substr(0, slash);
    const std::string inside = rest.substr(slash + 1);
    // A package reference stays inside its package directory: no '..' and no absolute part.
    bool escapes = name == "." || name == ".." || fs::path(inside).is_absolute();
    for (const auto& part : fs::path(inside)) escapes = escapes || part == "..";
    if (escapes)
      throw FileError("mesh reference '" + uri + "' leaves its package directory ('..' or an "
                      "absolute path after package://NAME/)");
    for (const auto& dir : package_dirs) {
      candidates.push_back(fs::path(dir) / name / inside);
      std::string trimmed = dir;
      while (trimmed.size() > 1 && trimmed.back() == '/') trimmed.pop_back();
      if (fs::path(trimmed).filename() == name) candidates.push_back(fs::path(trimmed) / inside);
    }
  } else if (uri.compare(0, file.size(), file) == 0) {
    candidates.push_back(fs::path(uri.substr(file.size())));
  } else {
    const fs::path p(uri);
    candidates.push_back(p.is_absolute() || base_dir.empty() ? p : fs::path(base_dir) / p);
  }
  std::error_code ec;
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return c.string();
  std::string tried;
  for (const auto& c : candidates) tried += (tried.empty() ? "" : ", ") + c.string();
  if (tried.empty()) tried = "none: no package_dirs given";
  throw FileError("cannot find mesh '" + uri + "' (tried " + tried + ")");
}

}  // namespace legible
