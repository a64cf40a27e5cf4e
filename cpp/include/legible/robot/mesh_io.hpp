// Triangle mesh files: binary and ASCII STL and Wavefront OBJ, read into legible::Mesh. Used for
// URDF <mesh> collision geometry and for Scene meshes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "legible/core/geometry.hpp"

namespace legible {

/// Reads a mesh file; the format follows the extension (.stl binary or ASCII, .obj; case
/// insensitive). Coordinates are taken as metres, as URDF does. Throws FileError naming the
/// path if the file cannot be opened, has an unknown extension, or holds no valid triangle.
std::shared_ptr<Mesh> loadMesh(const std::string& path);

/// Resolves a URDF mesh reference to a file path: `package://NAME/rest` against each of
/// `package_dirs` (DIR/NAME/rest, or DIR/rest when DIR's basename is NAME), `file://` by
/// stripping the scheme, and relative paths against `base_dir`. Throws FileError naming the
/// reference and the directories tried if no existing file matches.
std::string resolveMeshPath(const std::string& uri, const std::vector<std::string>& package_dirs,
                            const std::string& base_dir);

}  // namespace legible
