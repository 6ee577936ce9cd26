// The compiled-model cache: a hit gives the model MuJoCo compiles, bit for bit; any edit of the
// model's files selects another entry; a damaged entry is compiled again; references outside
// the model's folder and MOCCA_MODEL_CACHE=off disable it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mocca/robot/model_cache.hpp"
#include "mocca/robot/robot_model.hpp"

namespace fs = std::filesystem;
using namespace mocca::robot;

namespace {

struct Scratch {
  fs::path dir;
  Scratch() {
    char tmpl[] = "/tmp/mocca-cache-test-XXXXXX";
    dir = mkdtemp(tmpl);
    setenv("MOCCA_MODEL_CACHE", (dir / "cache").c_str(), 1);
    fs::copy(fs::path(MOCCA_SOURCE_DIR) / "models/humanoid", dir / "model",
             fs::copy_options::recursive);
  }
  ~Scratch() {
    unsetenv("MOCCA_MODEL_CACHE");
    fs::remove_all(dir);
  }
  fs::path xml() const { return dir / "model" / "humanoid.xml"; }
};

std::vector<char> bytes(const mjModel* m) {
  std::vector<char> b(mj_sizeModel(m));
  mj_saveModel(m, nullptr, b.data(), static_cast<int>(b.size()));
  return b;
}

std::string read(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::shared_ptr<mjModel> compileDirectly(const fs::path& xml) {
  char error[1000];
  return std::shared_ptr<mjModel>(mj_loadXML(xml.c_str(), nullptr, error, sizeof(error)),
                                  mj_deleteModel);
}

}  // namespace

TEST(ModelCache, HitGivesTheCompiledModelBitForBit) {
  Scratch s;
  const auto entry = modelCacheFile(s.xml());
  ASSERT_TRUE(entry.has_value());
  EXPECT_EQ(entry->parent_path(), s.dir / "cache");
  EXPECT_FALSE(fs::exists(*entry));
  const auto first = loadMjModel(s.xml());  // compiled, then stored
  ASSERT_TRUE(fs::exists(*entry));
  const auto cached = loadCachedModel(s.xml());
  ASSERT_NE(cached, nullptr);
  const auto second = loadMjModel(s.xml());
  const auto direct = compileDirectly(s.xml());
  ASSERT_NE(direct, nullptr);
  EXPECT_EQ(bytes(cached.get()), bytes(direct.get()));
  EXPECT_EQ(bytes(second.get()), bytes(direct.get()));
  EXPECT_EQ(bytes(first.get()), bytes(direct.get()));
}

TEST(ModelCache, AnyEditSelectsAnotherEntry) {
  Scratch s;
  const auto before = modelCacheFile(s.xml());
  ASSERT_TRUE(before.has_value());
  EXPECT_EQ(modelCacheFile(s.xml()), before);  // deterministic
  // A file beside the model (it could be an included file or a mesh).
  std::ofstream(s.dir / "model" / "extra.txt") << "x";
  const auto withFile = modelCacheFile(s.xml());
  EXPECT_NE(withFile, before);
  // One character of the model itself: the edited model is compiled, not the old one loaded.
  loadMjModel(s.xml());
  std::string text = read(s.xml());
  const std::string from = "timestep=\"0.001\"";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text = text.substr(0, at) + "timestep=\"0.0007\"" + text.substr(at + from.size());
  {
    std::ofstream out(s.xml());
    out << text;
  }
  EXPECT_NE(modelCacheFile(s.xml()), withFile);
  EXPECT_EQ(loadCachedModel(s.xml()), nullptr);
  EXPECT_DOUBLE_EQ(loadMjModel(s.xml())->opt.timestep, 0.0007);
}

TEST(ModelCache, DamagedEntryIsCompiledAgain) {
  Scratch s;
  const auto reference = loadMjModel(s.xml());
  const auto entry = modelCacheFile(s.xml());
  ASSERT_TRUE(entry && fs::exists(*entry));
  fs::resize_file(*entry, fs::file_size(*entry) / 2);
  EXPECT_EQ(loadCachedModel(s.xml()), nullptr);
  EXPECT_FALSE(fs::exists(*entry));  // removed
  const auto again = loadMjModel(s.xml());
  EXPECT_EQ(bytes(again.get()), bytes(reference.get()));
  EXPECT_TRUE(fs::exists(*entry));  // stored again
}

TEST(ModelCache, OffAndOutsideReferencesDisableIt) {
  Scratch s;
  {
    std::ofstream(s.dir / "model" / "outside.xml")
        << "<mujoco><include file=\"../other/robot.xml\"/></mujoco>\n";
  }
  EXPECT_FALSE(modelCacheFile(s.xml()).has_value());
  fs::remove(s.dir / "model" / "outside.xml");
  EXPECT_TRUE(modelCacheFile(s.xml()).has_value());
  setenv("MOCCA_MODEL_CACHE", "off", 1);
  EXPECT_TRUE(modelCacheFolder().empty());
  EXPECT_FALSE(modelCacheFile(s.xml()).has_value());
  loadMjModel(s.xml());
  EXPECT_FALSE(fs::exists(s.dir / "cache"));
}
