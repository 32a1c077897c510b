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

/// A suffix unique within this process and across processes: "<pid>.<counter>".
inline std::string uniqueSuffix() {
  static std::atomic<int> counter{0};
  return std::to_string(::getpid()) + "." + std::to_string(counter++);
}

}  // namespace colloco::mj::detail
