// Internal helpers for the code that runs external programs (ffmpeg, gnuplot): quoting, reading
// the end of a log, unique temporary names.
#pragma once

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>
#include <string>

namespace colloco::mj::detail {

/// `s` as one single-quoted /bin/sh word.
inline std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The last `maxChars` characters of a text file (e.g. a program's log), trailing blanks removed.
inline std::string readTail(const std::string& path, size_t maxChars) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  if (s.size() > maxChars) s = "..." + s.substr(s.size() - maxChars);
  return s;
}

/// Whether the file at `path` is a complete MP4: its top-level boxes tile the file exactly and
/// one is "moov" (an encoder that ran out of disk can exit 0 without writing it).
inline bool completeMp4(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const long long size = static_cast<long long>(in.tellg());
  long long at = 0;
  bool moov = false;
  while (at + 8 <= size) {
    unsigned char h[16];
    in.seekg(at);
    in.read(reinterpret_cast<char*>(h), 8);
    if (!in) return false;
    long long box = (static_cast<long long>(h[0]) << 24) | (h[1] << 16) | (h[2] << 8) | h[3];
    if (box == 1) {  // 64-bit size follows the type
      in.read(reinterpret_cast<char*>(h + 8), 8);
      if (!in) return false;
      box = 0;
      for (int k = 8; k < 16; ++k) box = (box << 8) | h[k];
    } else if (box == 0) {
      box = size - at;  // the box extends to the end of the file
    }
    if (box < 8 || at + box > size) return false;
    moov = moov || std::string(reinterpret_cast<char*>(h + 4), 4) == "moov";
    at += box;
  }
  return moov && at == size;
}

/// Whether the file at `path` is a PNG that ends with its IEND chunk.
inline bool completePng(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in || in.tellg() < 20) return false;
  in.seekg(-8, std::ios::end);
  char end[8];
  in.read(end, 8);
  return in && std::string(end, 4) == "IEND";
}

/// Whether the file at `path` is an SVG document that is closed ("</svg>" near its end).
inline bool completeSvg(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const long long size = static_cast<long long>(in.tellg());
  const long long tail = size < 64 ? size : 64;
  in.seekg(size - tail);
  std::string end(static_cast<size_t>(tail), '\0');
  in.read(end.data(), tail);
  return in && end.find("</svg>") != std::string::npos;
}

/// A suffix unique within this process and across processes: "<pid>.<counter>".
inline std::string uniqueSuffix() {
  static std::atomic<int> counter{0};
  return std::to_string(::getpid()) + "." + std::to_string(counter++);
}

}  // namespace colloco::mj::detail
