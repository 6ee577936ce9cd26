#include "mocca/video/video.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "mocca/io/subprocess.hpp"

namespace mocca::video {

namespace detail = io::detail;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string eglErrorText() {
  char buf[32];
  std::snprintf(buf, sizeof buf, "EGL error 0x%04x", static_cast<unsigned>(eglGetError()));
  return buf;
}

// The surfaceless EGL display is one per process: initialise it on first use and terminate it when
// the last renderer goes away.
class DisplayRef {
 public:
  static EGLDisplay acquire() {
    std::lock_guard lock(mutex_);
    if (count_ == 0) {
      const char* ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
      if (ext == nullptr || std::strstr(ext, "EGL_MESA_platform_surfaceless") == nullptr) {
        throw OffscreenUnavailable(
            "EGL has no surfaceless platform (EGL_MESA_platform_surfaceless); install "
            "libegl1 and libgl1-mesa-dri");
      }
      auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
          eglGetProcAddress("eglGetPlatformDisplayEXT"));
      if (get_display == nullptr) {
        throw OffscreenUnavailable("eglGetPlatformDisplayEXT is missing");
      }
      EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (display == EGL_NO_DISPLAY) {
        throw OffscreenUnavailable("no surfaceless EGL display (" + eglErrorText() + ")");
      }
      EGLint major = 0, minor = 0;
      if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
        throw OffscreenUnavailable("eglInitialize failed (" + eglErrorText() + ")");
      }
      display_ = display;
    }
    ++count_;
    return display_;
  }
  static void release() {
    std::lock_guard lock(mutex_);
    if (count_ > 0 && --count_ == 0) {
      eglTerminate(display_);
      display_ = EGL_NO_DISPLAY;
    }
  }

 private:
  static inline std::mutex mutex_;
  static inline int count_ = 0;
  static inline EGLDisplay display_ = EGL_NO_DISPLAY;
};

// MuJoCo reports rendering errors through mju_error, whose default handler exits the process.
// While the rendering context is created, errors are turned into exceptions instead.
thread_local bool throw_mujoco_errors = false;
void (*previous_error_handler)(const char*) = nullptr;
void throwingErrorHandler(const char* msg) {
  if (throw_mujoco_errors) throw OffscreenUnavailable(std::string("MuJoCo: ") + msg);
  if (previous_error_handler != nullptr) {
    previous_error_handler(msg);
  } else {
    std::fprintf(stderr, "MuJoCo error: %s\n", msg);
    std::abort();
  }
}

int resolveBody(const mjModel* m, const VideoOptions& o) {
  if (!o.track_body.empty()) {
    const int id = mj_name2id(m, mjOBJ_BODY, o.track_body.c_str());
    if (id < 0) {
      std::string names;
      for (int b = 0; b < m->nbody && b < 50; ++b) {
        const char* n = mj_id2name(m, mjOBJ_BODY, b);
        if (n != nullptr && *n != '\0') names += (names.empty() ? "" : ", ") + std::string(n);
      }
      throw std::invalid_argument("video: no body named \"" + o.track_body +
                                  "\" to track; bodies are: " + names);
    }
    return id;
  }
  if (o.track_body_id >= m->nbody || o.track_body_id < -1) {
    throw std::invalid_argument("video: track_body_id " + std::to_string(o.track_body_id) +
                                " out of range (model has " + std::to_string(m->nbody) +
                                " bodies)");
  }
  if (o.track_body_id >= 0) return o.track_body_id;
  return m->nbody > 1 ? 1 : 0;
}

using GetStringFn = const unsigned char* (*)(unsigned);
using GetIntegervFn = void (*)(unsigned, int*);
constexpr unsigned kGlVersion = 0x1F02;
constexpr unsigned kGlRenderer = 0x1F01;
constexpr unsigned kGlMaxRenderbufferSize = 0x84E8;

}  // namespace

struct OffscreenRenderer::Egl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  ~Egl() {
    if (context != EGL_NO_CONTEXT) {
      if (eglGetCurrentContext() == context) {
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      }
      eglDestroyContext(display, context);
    }
    if (display != EGL_NO_DISPLAY) DisplayRef::release();
  }
};

OffscreenRenderer::OffscreenRenderer(const mjModel* m, const VideoOptions& o)
    : model_(m), width_(o.width), height_(o.height), show_time_(o.show_time) {
  if (m == nullptr) throw std::invalid_argument("video: null model");
  if (o.width <= 0 || o.height <= 0) {
    throw std::invalid_argument("video: size must be positive, got " + std::to_string(o.width) +
                                "x" + std::to_string(o.height));
  }
  const bool small = m->vis.global.offwidth < o.width || m->vis.global.offheight < o.height;
  if (small && !o.enlarge_offscreen) {
    throw std::invalid_argument(
        "video: the model's offscreen buffer is " + std::to_string(m->vis.global.offwidth) + "x" +
        std::to_string(m->vis.global.offheight) + " but the video is " + std::to_string(o.width) +
        "x" + std::to_string(o.height) + ": set <visual><global offwidth=\"" +
        std::to_string(o.width) + "\" offheight=\"" + std::to_string(o.height) +
        "\"/></visual> in the MJCF (or enable enlarge_offscreen)");
  }
  if (o.multisamples > 16) {
    throw std::invalid_argument("video: multisamples must be at most 16, got " +
                                std::to_string(o.multisamples));
  }
  const int body = resolveBody(m, o);

  egl_ = std::make_unique<Egl>();
  egl_->display = DisplayRef::acquire();
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                   EGL_PBUFFER_BIT,
                                   EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_DEPTH_SIZE,
                                   24,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (eglChooseConfig(egl_->display, config_attribs, &config, 1, &num_configs) != EGL_TRUE ||
      num_configs < 1) {
    throw OffscreenUnavailable("no EGL config with pbuffer and desktop OpenGL (" + eglErrorText() +
                               ")");
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    throw OffscreenUnavailable("eglBindAPI(EGL_OPENGL_API) failed (" + eglErrorText() + ")");
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
  egl_->context = eglCreateContext(egl_->display, config, EGL_NO_CONTEXT, context_attribs);
  if (egl_->context == EGL_NO_CONTEXT) {
    throw OffscreenUnavailable("cannot create a compatibility-profile OpenGL context (" +
                               eglErrorText() + ")");
  }
  if (eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl_->context) != EGL_TRUE) {
    throw OffscreenUnavailable("eglMakeCurrent without a surface failed (" + eglErrorText() + ")");
  }

  // Check what MuJoCo will need before it gets the chance to exit the process.
  auto get_string = reinterpret_cast<GetStringFn>(eglGetProcAddress("glGetString"));
  auto get_integerv = reinterpret_cast<GetIntegervFn>(eglGetProcAddress("glGetIntegerv"));
  if (get_string == nullptr || get_integerv == nullptr) {
    throw OffscreenUnavailable("OpenGL entry points not found through EGL");
  }
  const char* version = reinterpret_cast<const char*>(get_string(kGlVersion));
  int gl_major = 0, gl_minor = 0;
  if (version == nullptr || std::sscanf(version, "%d.%d", &gl_major, &gl_minor) != 2 ||
      gl_major * 10 + gl_minor < 15) {
    const char* renderer = reinterpret_cast<const char*>(get_string(kGlRenderer));
    throw OffscreenUnavailable(std::string("OpenGL 1.5 or newer needed, got ") +
                               (version ? version : "none") + " (" +
                               (renderer ? renderer : "unknown renderer") + ")");
  }
  int max_size = 0;
  get_integerv(kGlMaxRenderbufferSize, &max_size);
  if (max_size > 0 && (o.width > max_size || o.height > max_size)) {
    throw std::invalid_argument(
        "video: " + std::to_string(o.width) + "x" + std::to_string(o.height) +
        " exceeds the OpenGL renderbuffer limit of " + std::to_string(max_size) + " pixels");
  }

  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjModel* copy = nullptr;
  const mjModel* for_context = m;
  const bool resample = o.multisamples >= 0 && o.multisamples != m->vis.quality.offsamples;
  if (small || resample) {
    copy = mj_copyModel(nullptr, m);
    copy->vis.global.offwidth = std::max(o.width, m->vis.global.offwidth);
    copy->vis.global.offheight = std::max(o.height, m->vis.global.offheight);
    if (resample) copy->vis.quality.offsamples = o.multisamples;
    for_context = copy;
  }
  previous_error_handler = mju_user_error;
  mju_user_error = throwingErrorHandler;
  throw_mujoco_errors = true;
  try {
    mjv_makeScene(m, &scene_, o.max_geoms);
    mjr_makeContext(for_context, &context_, mjFONTSCALE_150);
  } catch (...) {
    throw_mujoco_errors = false;
    mju_user_error = previous_error_handler;
    if (copy != nullptr) mj_deleteModel(copy);
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw;
  }
  throw_mujoco_errors = false;
  mju_user_error = previous_error_handler;
  if (copy != nullptr) mj_deleteModel(copy);

  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth < o.width ||
      context_.offHeight < o.height) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw OffscreenUnavailable("MuJoCo's offscreen framebuffer is not usable (" +
                               std::to_string(context_.offWidth) + "x" +
                               std::to_string(context_.offHeight) + ")");
  }
  scene_.flags[mjRND_SHADOW] = o.shadows ? 1 : 0;
  scene_.flags[mjRND_REFLECTION] = o.reflections ? 1 : 0;

  if (o.camera) {
    camera_ = *o.camera;
  } else {
    mjv_defaultCamera(&camera_);
    camera_.type = body > 0 ? mjCAMERA_TRACKING : mjCAMERA_FREE;
    camera_.trackbodyid = body;
    camera_.distance = o.distance_m;
    camera_.azimuth = o.azimuth_rad * kRadToDeg;
    camera_.elevation = o.elevation_rad * kRadToDeg;
    if (body == 0) {
      for (int i = 0; i < 3; ++i) camera_.lookat[i] = m->stat.center[i];
    }
  }
  if (o.option) {
    option_ = *o.option;
  } else {
    mjv_defaultOption(&option_);
  }
  mjv_defaultPerturb(&perturb_);
  const std::size_t bytes = static_cast<std::size_t>(width_) * height_ * 3;
  raw_.assign(bytes, 0);
  pixels_.assign(bytes, 0);
}

OffscreenRenderer::~OffscreenRenderer() {
  makeCurrent();
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void OffscreenRenderer::makeCurrent() const {
  if (eglGetCurrentContext() != egl_->context) {
    eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl_->context);
  }
}

std::span<const std::uint8_t> OffscreenRenderer::render(const mjData* d) {
  makeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  // A tracking camera moves its look-at point towards the body smoothly; start it on the body so
  // that the first frames do not pan in from the origin.
  if (first_render_ && camera_.type == mjCAMERA_TRACKING && camera_.trackbodyid >= 0 &&
      camera_.trackbodyid < model_->nbody) {
    for (int i = 0; i < 3; ++i) camera_.lookat[i] = d->subtree_com[3 * camera_.trackbodyid + i];
  }
  first_render_ = false;
  // mjv_updateScene takes a non-const mjData only to use its scratch stack, which it restores.
  mjv_updateScene(model_, const_cast<mjData*>(d), &option_, &perturb_, &camera_, mjCAT_ALL,
                  &scene_);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  if (show_time_) {
    char text[64];
    std::snprintf(text, sizeof text, "t = %.2f s", d->time);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, text, nullptr, &context_);
  }
  mjr_readPixels(raw_.data(), nullptr, viewport, &context_);
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(pixels_.data() + static_cast<std::size_t>(y) * row,
                raw_.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row);
  }
  return pixels_;
}

struct VideoRecorder::Encoder {
  detail::PipedProcess process;
  Encoder(const std::vector<std::string>& argv) : process(argv, "install ffmpeg") {}
};

namespace {

const VideoOptions& checkVideoOptions(const VideoOptions& o) {
  if (o.path.empty()) throw std::invalid_argument("video: no output path");
  if (o.width % 2 != 0 || o.height % 2 != 0) {
    throw std::invalid_argument("video: width and height must be even for yuv420p, got " +
                                std::to_string(o.width) + "x" + std::to_string(o.height));
  }
  if (!(o.fps > 0.0) || !std::isfinite(o.fps)) {
    throw std::invalid_argument("video: fps must be positive, got " + std::to_string(o.fps));
  }
  if (o.crf < 0 || o.crf > 51) {
    throw std::invalid_argument("video: crf must be in 0..51, got " + std::to_string(o.crf));
  }
  return o;
}

}  // namespace

VideoRecorder::VideoRecorder(const mjModel* m, const VideoOptions& options)
    : renderer_(m, checkVideoOptions(options)), path_(options.path), fps_(options.fps) {
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.6g", fps_);
  const std::string size = std::to_string(options.width) + "x" + std::to_string(options.height);
  // "file:" makes ffmpeg read the path literally (no protocol prefixes, no leading '-').
  try {
    encoder_ = std::make_unique<Encoder>(std::vector<std::string>{"ffmpeg",
                                                                  "-hide_banner",
                                                                  "-loglevel",
                                                                  "error",
                                                                  "-y",
                                                                  "-f",
                                                                  "rawvideo",
                                                                  "-pix_fmt",
                                                                  "rgb24",
                                                                  "-s",
                                                                  size,
                                                                  "-r",
                                                                  fps,
                                                                  "-i",
                                                                  "-",
                                                                  "-c:v",
                                                                  "libx264",
                                                                  "-pix_fmt",
                                                                  "yuv420p",
                                                                  "-preset",
                                                                  "veryfast",
                                                                  "-crf",
                                                                  std::to_string(options.crf),
                                                                  "file:" + path_.string()});
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("video " + path_.string() + ": " + e.what());
  }
}

VideoRecorder::~VideoRecorder() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() reports errors to callers who ask
  }
}

void VideoRecorder::addFrame(const mjData* d) {
  if (!encoder_) throw std::logic_error("video " + path_.string() + ": recorder is closed");
  const std::span<const std::uint8_t> image = renderer_.render(d);
  if (!encoder_->process.write(image.data(), image.size())) {
    const detail::ProcessResult r = encoder_->process.finish();
    encoder_.reset();
    throw std::runtime_error("video " + path_.string() + ": ffmpeg stopped (exit " +
                             std::to_string(r.exit_code) + "): " + r.output);
  }
  if (frames_ == 0) first_time_s_ = d->time;
  ++frames_;
}

bool VideoRecorder::addFrameIfDue(const mjData* d) {
  // Half a simulation step of tolerance would need the step; 1 µs absorbs rounding of d->time.
  if (frames_ > 0 && d->time + 1e-6 < first_time_s_ + frames_ / fps_) return false;
  addFrame(d);
  return true;
}

void VideoRecorder::close() {
  if (!encoder_) return;
  const detail::ProcessResult r = encoder_->process.finish();
  encoder_.reset();
  if (r.exit_code != 0) {
    throw std::runtime_error(
        "video " + path_.string() + ": ffmpeg failed (exit " + std::to_string(r.exit_code) +
        (r.signal != 0 ? ", signal " + std::to_string(r.signal) : "") + "): " + r.output);
  }
}

}  // namespace mocca::video
