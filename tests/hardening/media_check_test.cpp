// The completeness checks run before a video, PNG or SVG is renamed into place: an encoder that
// ran out of disk can exit 0 with a file that lacks its end (an MP4 without its moov box).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../../mujoco_bridge/src/process_util.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;

// A copy of `path` without its last `cut` bytes.
std::string truncatedCopy(const std::string& path, std::uintmax_t cut) {
  const std::string copy = path + ".cut";
  fs::copy_file(path, copy, fs::copy_options::overwrite_existing);
  fs::resize_file(copy, fs::file_size(copy) - cut);
  return copy;
}

TEST(MediaChecks, CompleteFilesPassTruncatedOnesFail) {
  const std::string dir = test::makeTempDir("colloco-media");
  const auto r = test::runCommand(
      "ffmpeg -hide_banner -loglevel error -f lavfi -i color=c=red:s=64x48:d=0.2 -c:v libx264 "
      "-pix_fmt yuv420p " +
      dir +
      "/v.mp4 && ffmpeg -hide_banner -loglevel error -f lavfi -i "
      "color=c=blue:s=16x16 -frames:v 1 " +
      dir + "/i.png");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(mj::detail::completeMp4(dir + "/v.mp4"));
  EXPECT_FALSE(mj::detail::completeMp4(truncatedCopy(dir + "/v.mp4", 1)));
  EXPECT_FALSE(mj::detail::completeMp4(truncatedCopy(dir + "/v.mp4", 400)));
  EXPECT_TRUE(mj::detail::completePng(dir + "/i.png"));
  EXPECT_FALSE(mj::detail::completePng(truncatedCopy(dir + "/i.png", 1)));
  test::writeFile(dir + "/f.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\"><g/></svg>\n");
  EXPECT_TRUE(mj::detail::completeSvg(dir + "/f.svg"));
  EXPECT_FALSE(mj::detail::completeSvg(truncatedCopy(dir + "/f.svg", 8)));
  EXPECT_FALSE(mj::detail::completeMp4(dir + "/missing.mp4"));
}

}  // namespace
}  // namespace colloco
