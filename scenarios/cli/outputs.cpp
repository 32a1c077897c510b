// Run ids and the record of a command's outputs (report.json's "outputs").
#include <cstdint>
#include <ctime>
#include <random>

#include "commands.hpp"

namespace colloco::cli {

std::string newRunId() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%dT%H%M%SZ", &utc);
  std::random_device random;
  char id[64];
  std::snprintf(id, sizeof(id), "%s-%08x", stamp, static_cast<unsigned>(random()));
  return id;
}

std::string contentHash(const std::string& content) {
  // FNV-1a, 64 bits: a fingerprint that tells one run's file from another's, not a security hash
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : content) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

void RunOutputs::add(const std::string& relativePath, const std::string& content) {
  files_[relativePath] = {{"bytes", content.size()}, {"fnv1a64", contentHash(content)}};
}

void RunOutputs::addFile(const std::string& relativePath) {
  std::string content;
  const std::string path = (std::filesystem::path(dir_) / relativePath).string();
  const std::string why = readWholeFile(path, content);
  if (!why.empty()) throw OutputError(path + ": cannot read back the file just written: " + why);
  add(relativePath, content);
}

void RunOutputs::addFigure(const std::string& pngPath) {
  addFile(pngPath);
  const std::string svg = std::filesystem::path(pngPath).replace_extension(".svg").string();
  if (std::filesystem::is_regular_file(std::filesystem::path(dir_) / svg)) addFile(svg);
}

}  // namespace colloco::cli
