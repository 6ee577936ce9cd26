#pragma once
// Offscreen MuJoCo rendering without a display, and MP4 video of a simulation.
//
// Rendering uses EGL's surfaceless platform on Mesa (no X server, no GPU needed) with a
// compatibility-profile OpenGL context, and MuJoCo's offscreen framebuffer. Frames are piped as raw
// rgb24 into ffmpeg (libx264, yuv420p). If EGL cannot give a display or a context, the constructors
// throw OffscreenUnavailable, so that callers can skip video gracefully.
//
// Threading: a renderer's OpenGL context is made current on the calling thread in each call; use
// one renderer from one thread at a time.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace mocca::video {

/// Thrown when headless rendering cannot start (no EGL display, config or context, or too old an
/// OpenGL). what() starts with "offscreen rendering unavailable: ".
class OffscreenUnavailable : public std::runtime_error {
 public:
  explicit OffscreenUnavailable(const std::string& reason)
      : std::runtime_error("offscreen rendering unavailable: " + reason) {}
};

/// What to render and how to encode it. The camera fields describe a free camera tracking a body
/// (mjCAMERA_TRACKING: it follows the body's subtree centre of mass), the useful default for a
/// humanoid; `camera` and `option` give full control over MuJoCo's mjvCamera and mjvOption.
struct VideoOptions {
  std::filesystem::path path{};  ///< output MP4 file (overwritten); unused by OffscreenRenderer
  int width = 800;               ///< image width in pixels (even, for yuv420p)
  int height = 600;              ///< image height in pixels (even, for yuv420p)
  double fps = 30.0;             ///< frames per second of the video, 1/s
  std::string track_body{};      ///< name of the body to track; empty: use track_body_id
  int track_body_id = -1;        ///< body id to track; -1 (and no name): body 1, the first body
                                 ///< below the world (a floating robot's base), if any
  double distance_m = 3.0;       ///< camera distance from the tracked point, m
  double azimuth_rad = std::numbers::pi / 2;  ///< camera azimuth about world z, rad (MuJoCo's
                                              ///< convention: π/2 looks along +y)
  double elevation_rad = -0.25;               ///< camera elevation, rad (negative: from above)
  std::optional<mjvCamera> camera{};          ///< if set, used as is instead of the fields above
  std::optional<mjvOption> option{};          ///< if set, used as is; default mjv_defaultOption
  bool shadows = false;                       ///< shadows (about 4× slower on llvmpipe)
  bool reflections = false;                   ///< reflections (slower)
  /// Multisamples of the offscreen buffer (anti-aliasing): -1 keeps the model's
  /// vis.quality.offsamples (MuJoCo's default is 4), 0 turns it off (about 2× faster on llvmpipe).
  int multisamples = -1;
  bool show_time = true;  ///< draw "t = … s" (mjData::time) in the top-left corner
  /// If the model's vis.global.offwidth/offheight (the offscreen buffer size) are smaller than the
  /// image, render with a private copy of the model whose buffer is large enough. If false, such a
  /// model is an error whose message says what to set in the MJCF.
  bool enlarge_offscreen = true;
  int max_geoms = 10000;  ///< capacity of the abstract scene (mjv_makeScene)
  int crf = 23;           ///< x264 constant rate factor (0–51, lower is better quality)
};

/// Renders a MuJoCo model offscreen into an RGB image. Owns an EGL context, an mjvScene and an
/// mjrContext. The model must outlive the renderer and keep its structure (sizes, meshes);
/// changes of positions, colours or sizes are seen in the next frame.
class OffscreenRenderer {
 public:
  /// @throws OffscreenUnavailable if EGL/OpenGL cannot be set up
  /// @throws std::invalid_argument for a bad size or unknown body (the message names it), or a too
  ///         small offscreen buffer when enlarge_offscreen is false
  OffscreenRenderer(const mjModel* m, const VideoOptions& options);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders the state `d` (positions as computed by mj_forward/mj_step) and returns the image:
  /// width()×height() RGB pixels, 3 bytes each, top row first. The span stays valid until the
  /// next render. `d` is not modified (MuJoCo's scene update uses its scratch stack only).
  std::span<const std::uint8_t> render(const mjData* d);
  /// The last rendered image (as returned by render()), or zeros before the first.
  std::span<const std::uint8_t> pixels() const { return pixels_; }

  int width() const { return width_; }
  int height() const { return height_; }
  /// The camera and visualisation options used by the next render; modify freely.
  mjvCamera& camera() { return camera_; }
  mjvOption& option() { return option_; }
  /// The abstract scene (e.g. to change scene flags or add decorative geoms after updates).
  mjvScene& scene() { return scene_; }

 private:
  void makeCurrent() const;

  const mjModel* model_;
  int width_;
  int height_;
  bool show_time_;
  bool first_render_ = true;
  struct Egl;
  std::unique_ptr<Egl> egl_;
  mjvScene scene_;
  mjrContext context_;
  mjvCamera camera_;
  mjvOption option_;
  mjvPerturb perturb_;
  std::vector<std::uint8_t> raw_;     // bottom-up rows from mjr_readPixels
  std::vector<std::uint8_t> pixels_;  // top-down rows
};

/// Records an MP4 video of a simulation: each frame is rendered offscreen and piped into ffmpeg.
/// ffmpeg must be on PATH.
class VideoRecorder {
 public:
  /// Starts ffmpeg writing options.path.
  /// @throws OffscreenUnavailable, std::invalid_argument as OffscreenRenderer (also for odd
  ///         sizes or fps <= 0); std::runtime_error if ffmpeg cannot be started
  VideoRecorder(const mjModel* m, const VideoOptions& options);
  /// Closes the video, ignoring errors (call close() to see them).
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  /// Renders `d` and appends it as the next frame.
  /// @throws std::runtime_error if ffmpeg has failed (with its message); std::logic_error after
  ///         close()
  void addFrame(const mjData* d);
  /// Appends a frame if one is due at the simulation time d->time (s): the first call always adds
  /// one, later calls when d->time has reached the next multiple of 1/fps after the first frame's
  /// time. Call it every simulation step to get a real-time video. Returns true if it added one.
  bool addFrameIfDue(const mjData* d);
  /// Finishes the file and waits for ffmpeg. Idempotent.
  /// @throws std::runtime_error if ffmpeg reports an error (with its message)
  void close();

  /// Frames added so far.
  int numFrames() const { return frames_; }
  /// The renderer (camera, options, last image).
  OffscreenRenderer& renderer() { return renderer_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Encoder;
  OffscreenRenderer renderer_;
  std::filesystem::path path_{};
  double fps_;
  std::unique_ptr<Encoder> encoder_;
  int frames_ = 0;
  double first_time_s_ = 0.0;
};

}  // namespace mocca::video
