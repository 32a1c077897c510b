// Mesh files for MuJoCo: the URDF's own file when MuJoCo 2.2.2 reads it (binary STL, OBJ), else
// a binary STL converted through Assimp (COLLADA, ASCII STL, PLY, ...).
#pragma once

#include <string>

namespace colloco::mj::detail {

/// The path of a file MuJoCo can read for the mesh at `path` (absolute). Binary STL and OBJ are
/// returned as they are. Other files are read by Assimp (triangulated, node transforms and the
/// file's unit applied, COLLADA's up axis left as in the file, as ROS tools do) and written as a
/// binary STL into `folder` (created if missing) under a name made of the file's stem and a hash
/// of its bytes, so that exports of the same mesh share one converted file and the MJCF text
/// stays the same. Throws std::invalid_argument naming `path` when the mesh cannot be read or has
/// no triangles, OutputError when the converted file cannot be written.
std::string mujocoMeshFile(const std::string& path, const std::string& folder);

/// The folder converted meshes go to when MjcfOptions::meshFolder is empty:
/// $TMPDIR/colloco-meshes (or the system's temporary folder).
std::string defaultMeshFolder();

}  // namespace colloco::mj::detail
