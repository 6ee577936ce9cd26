#include "mocca/video/video.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>

#include "io/test_util.hpp"

namespace mocca::video {
namespace {

constexpr const char* kBoxOnPlane = R"(
<mujoco model="falling_box">
  <visual><global offwidth="640" offheight="480"/></visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".2 .3 .4" rgb2=".8 .8 .8"
             width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="4 4"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid"/>
    <body name="box" pos="0 0 1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" rgba="0.9 0.2 0.2 1"/>
    </body>
  </worldbody>
</mujoco>)";

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::unique_ptr<mjModel, ModelDeleter> loadBox(const std::filesystem::path& dir) {
  const auto xml = dir / "box.xml";
  std::FILE* f = std::fopen(xml.c_str(), "w");
  std::fputs(kBoxOnPlane, f);
  std::fclose(f);
  char error[1000] = "";
  mjModel* m = mj_loadXML(xml.c_str(), nullptr, error, sizeof error);
  EXPECT_NE(m, nullptr) << error;
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

std::string run(const std::string& command) {
  std::string out;
  std::FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  ::pclose(p);
  return out;
}

double variance(std::span<const std::uint8_t> pixels) {
  double sum = 0, sum2 = 0;
  for (std::uint8_t v : pixels) {
    sum += v;
    sum2 += double(v) * v;
  }
  const double n = static_cast<double>(pixels.size());
  return sum2 / n - (sum / n) * (sum / n);
}

TEST(Video, RecordsFallingBox) {
  const auto dir = io::testing::freshDir("video");
  auto m = loadBox(dir);
  ASSERT_TRUE(m);
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m.get()));
  const auto path = dir / "box.mp4";
  constexpr int kFrames = 20;
  std::unique_ptr<VideoRecorder> rec;
  try {
    rec = std::make_unique<VideoRecorder>(m.get(), VideoOptions{.path = path,
                                                                .width = 320,
                                                                .height = 240,
                                                                .fps = 25,
                                                                .track_body = "box",
                                                                .distance_m = 2.0});
  } catch (const OffscreenUnavailable& e) {
    GTEST_SKIP() << e.what();
  }
  double max_variance = 0;
  while (rec->numFrames() < kFrames) {
    mj_step(m.get(), d.get());
    if (rec->addFrameIfDue(d.get())) {
      max_variance = std::max(max_variance, variance(rec->renderer().pixels()));
    }
  }
  rec->close();
  EXPECT_NEAR(d->time, (kFrames - 1) / 25.0, 0.01);
  EXPECT_GT(max_variance, 100.0) << "rendered frames look uniform";

  ASSERT_TRUE(std::filesystem::exists(path));
  const std::string probe =
      run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=width,height,nb_read_frames,codec_name -of default=noprint_wrappers=1 '" +
          path.string() + "'");
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("width=320"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=240"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=" + std::to_string(kFrames)), std::string::npos) << probe;
}

TEST(Video, RendererImageIsTopDownAndOffscreenBufferIsChecked) {
  const auto dir = io::testing::freshDir("video");
  auto m = loadBox(dir);
  ASSERT_TRUE(m);
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  VideoOptions opt{.width = 800, .height = 600, .enlarge_offscreen = false};
  try {
    OffscreenRenderer probe(m.get(), VideoOptions{.width = 64, .height = 48});
  } catch (const OffscreenUnavailable& e) {
    GTEST_SKIP() << e.what();
  }
  try {
    OffscreenRenderer r(m.get(), opt);
    FAIL() << "expected std::invalid_argument for an 800x600 image with a 640x480 buffer";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("offwidth=\"800\""), std::string::npos) << e.what();
  }
  // Larger than the model's buffer, enlarged on a private copy. Looking down from above the
  // floor, then tilted so that the top of the image is sky: top rows darker than bottom rows.
  opt.enlarge_offscreen = true;
  opt.show_time = false;
  opt.track_body = "box";
  opt.elevation_rad = -0.05;
  opt.distance_m = 2.5;
  OffscreenRenderer r(m.get(), opt);
  const auto image = r.render(d.get());
  ASSERT_EQ(image.size(), 800u * 600u * 3u);
  EXPECT_GT(variance(image), 100.0);
  const auto rowMean = [&](int y) {
    double s = 0;
    for (int x = 0; x < 800 * 3; ++x) s += image[static_cast<std::size_t>(y) * 800 * 3 + x];
    return s / (800 * 3);
  };
  // The floor (light checker) fills the bottom; the top is MuJoCo's default dark background.
  EXPECT_LT(rowMean(5), rowMean(595)) << "image seems upside down";
}

TEST(Video, FfmpegFailureIsReportedNotFatal) {
  const auto dir = io::testing::freshDir("video");
  auto m = loadBox(dir);
  ASSERT_TRUE(m);
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  std::unique_ptr<VideoRecorder> rec;
  try {
    rec = std::make_unique<VideoRecorder>(
        m.get(),
        VideoOptions{.path = dir / "no" / "such" / "dir.mp4", .width = 320, .height = 240});
  } catch (const OffscreenUnavailable& e) {
    GTEST_SKIP() << e.what();
  }
  // ffmpeg exits when it cannot open the output: a write then hits a broken pipe (which must not
  // kill the test with SIGPIPE) or close() reports the exit status.
  std::string message;
  try {
    for (int i = 0; i < 30; ++i) rec->addFrame(d.get());
    rec->close();
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("ffmpeg"), std::string::npos) << message;
  EXPECT_NE(message.find("dir.mp4"), std::string::npos) << message;
}

TEST(Video, BadOptions) {
  const auto dir = io::testing::freshDir("video");
  auto m = loadBox(dir);
  ASSERT_TRUE(m);
  EXPECT_THROW(VideoRecorder(m.get(), VideoOptions{.path = dir / "a.mp4", .width = 321}),
               std::invalid_argument);
  EXPECT_THROW(VideoRecorder(m.get(), VideoOptions{.path = dir / "a.mp4", .fps = 0}),
               std::invalid_argument);
  try {
    OffscreenRenderer r(m.get(), VideoOptions{.width = 64, .height = 48, .track_body = "nobody"});
    FAIL();
  } catch (const OffscreenUnavailable& e) {
    GTEST_SKIP() << e.what();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("box"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mocca::video
