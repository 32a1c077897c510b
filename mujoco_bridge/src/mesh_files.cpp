#include "mesh_files.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "colloco/util/file_io.hpp"

namespace colloco::mj::detail {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// A binary STL is an 80-byte header, a 32-bit triangle count n and 50 bytes per triangle.
// MuJoCo reads only these; an ASCII STL ("solid ...") does not have this size.
bool isBinaryStl(const std::string& bytes) {
  if (bytes.size() < 84) return false;
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  return n > 0 && bytes.size() == 84 + 50 * static_cast<std::uint64_t>(n);
}

// FNV-1a, 64 bits: names the converted file after the source's bytes.
std::string hashHex(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void put(std::string& out, const void* data, size_t n) {
  out.append(static_cast<const char*>(data), n);
}

// Binary STL of every triangle of the scene (vertices already in the root's frame).
std::string binaryStl(const aiScene& scene) {
  std::uint32_t count = 0;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f)
      if (mesh.mFaces[f].mNumIndices == 3) ++count;
  }
  std::string out(80, '\0');
  const char header[] = "colloco: converted by Assimp for MuJoCo";
  std::memcpy(out.data(), header, sizeof(header) - 1);
  put(out, &count, 4);
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      const aiVector3D& a = mesh.mVertices[face.mIndices[0]];
      const aiVector3D& b = mesh.mVertices[face.mIndices[1]];
      const aiVector3D& c = mesh.mVertices[face.mIndices[2]];
      aiVector3D normal = (b - a) ^ (c - a);
      if (normal.Length() > 0) normal.Normalize();
      const float values[12] = {normal.x, normal.y, normal.z, a.x, a.y, a.z,
                                b.x,      b.y,      b.z,      c.x, c.y, c.z};
      put(out, values, sizeof(values));
      const std::uint16_t attributes = 0;
      put(out, &attributes, 2);
    }
  }
  return out;
}

}  // namespace

std::string defaultMeshFolder() {
  std::error_code ec;
  const std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
  return ((ec ? std::filesystem::path("/tmp") : tmp) / "colloco-meshes").string();
}

std::string mujocoMeshFile(const std::string& path, const std::string& folder) {
  std::string bytes;
  const std::string error = readWholeFile(path, bytes);
  if (!error.empty()) throw std::invalid_argument(path + ": cannot read the mesh: " + error);
  const std::string ext = lowerExtension(path);
  if (ext == ".obj" || (ext == ".stl" && isBinaryStl(bytes))) return path;

  const std::filesystem::path target =
      std::filesystem::path(folder) /
      (std::filesystem::path(path).stem().string() + "-" + hashHex(bytes) + ".stl");
  std::error_code ec;
  if (std::filesystem::is_regular_file(target, ec)) return target.string();  // converted before

  Assimp::Importer importer;
  // COLLADA's <up_axis> is not applied: URDF tools (rviz, Gazebo) take the coordinates as written
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFileFromMemory(
      bytes.data(), bytes.size(),
      aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType,
      ext.empty() ? "" : ext.c_str() + 1);
  if (!scene || !scene->mRootNode)
    throw std::invalid_argument(
        path + ": cannot read the mesh (Assimp: " + importer.GetErrorString() + ")");
  const std::string stl = binaryStl(*scene);
  if (stl.size() <= 84) throw std::invalid_argument(path + ": the mesh has no triangles");
  createDirectories(folder);
  writeFileAtomically(target.string(), stl);
  return target.string();
}

}  // namespace colloco::mj::detail
