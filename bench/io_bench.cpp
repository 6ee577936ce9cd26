// Cost of the io module's per-tick work: one CSV row of 200 columns (the 1 kHz log) and one
// offscreen video frame.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "mocca/io/csv.hpp"
#include "mocca/video/video.hpp"

namespace {

void BM_CsvWriteRow(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<std::string> names{"t_s"};
  for (int i = 1; i < n; ++i) {
    std::string name = "c";
    name += std::to_string(i);
    name += "_m";
    names.push_back(name);
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("mocca_io_bench_" + std::to_string(::getpid()) + ".csv");
  std::vector<double> row(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) row[static_cast<std::size_t>(i)] = std::sin(0.37 * i) * 1.2345;
  {
    mocca::io::CsvWriter writer(path, names);
    double t = 0.0;
    for (auto _ : state) {
      row[0] = t;
      t += 1e-3;
      writer.writeRow(row);
    }
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_CsvWriteRow)->Arg(200)->Unit(benchmark::kMicrosecond);

// The project's humanoid in its first keyframe (or qpos0), rendered at 800x800 with shadows and
// reflections off. Arg 0: render only; arg 1: render and encode with ffmpeg; arg 2: render only
// without multisampling.
void BM_VideoFrame(benchmark::State& state) {
  const std::string xml = std::string(MOCCA_SOURCE_DIR) + "/models/humanoid/humanoid.xml";
  char error[1000] = "";
  mjModel* m = mj_loadXML(xml.c_str(), nullptr, error, sizeof error);
  if (m == nullptr) {
    state.SkipWithError(error);
    return;
  }
  mjData* d = mj_makeData(m);
  if (m->nkey > 0) mj_resetDataKeyframe(m, d, 0);
  mj_forward(m, d);
  const auto path = std::filesystem::temp_directory_path() /
                    ("mocca_io_bench_" + std::to_string(::getpid()) + ".mp4");
  const mocca::video::VideoOptions options{
      .path = path, .width = 800, .height = 800, .multisamples = state.range(0) == 2 ? 0 : -1};
  try {
    if (state.range(0) != 1) {
      mocca::video::OffscreenRenderer renderer(m, options);
      for (auto _ : state) benchmark::DoNotOptimize(renderer.render(d).data());
    } else {
      mocca::video::VideoRecorder recorder(m, options);
      for (auto _ : state) recorder.addFrame(d);
      recorder.close();
    }
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
  std::error_code ec;
  std::filesystem::remove(path, ec);
  mj_deleteData(d);
  mj_deleteModel(m);
}
BENCHMARK(BM_VideoFrame)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
