// Sweeps as jobs: SHA-256 (libcrypto) against sha256sum and FIPS 180-4's vectors, job keys that
// change with every input and only then, the cache (only missing jobs run), failed and killed jobs
// reported, the Wilson interval against its defining quadratic, the push sweep's merge identical to
// the sequential sweep, and the Monte-Carlo draws.

#include <gtest/gtest.h>

#include "support/temp.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "mocca/common/error.hpp"
#include "mocca/common/paths.hpp"
#include "mocca/io/json.hpp"
#include "mocca/scenario/jobs.hpp"
#include "mocca/scenario/monte_carlo.hpp"
#include "mocca/scenario/push_sweep_jobs.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mocca::scenario;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Sha256, FipsVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Every length around the padding's block boundaries, against coreutils' sha256sum.
TEST(Sha256, MatchesSha256sumAtEveryLengthUpTo200) {
  const fs::path dir = mocca::test::tempDir();
  std::mt19937 rng(7);
  for (int n = 0; n <= 200; n += (n < 130 ? 1 : 7)) {
    std::string s(n, '\0');
    for (char& c : s) c = static_cast<char>(rng() & 0xff);
    const fs::path f = dir / "bytes";
    std::ofstream(f, std::ios::binary) << s;
    std::FILE* p = popen(("sha256sum " + f.string()).c_str(), "r");
    ASSERT_NE(p, nullptr);
    char buf[65] = {};
    ASSERT_EQ(std::fread(buf, 1, 64, p), 64u);
    pclose(p);
    EXPECT_EQ(sha256Hex(s), std::string(buf, 64)) << "length " << n;
    EXPECT_EQ(fileSha256(f), std::string(buf, 64));
  }
}

// A copy of the humanoid, its model, the default controller and push.yaml in a temp tree.
struct Tree {
  fs::path root, scenario, robot, model_xml, controller;
  Tree() : root(mocca::test::tempDir() / "tree") {
    const fs::path src = mocca::sourceDir();
    fs::remove_all(root);
    for (const char* d : {"robots", "models", "controllers", "scenarios"})
      fs::create_directories(root / d);
    fs::copy(src / "models/humanoid", root / "models/humanoid", fs::copy_options::recursive);
    robot = root / "robots/humanoid.yaml";
    controller = root / "controllers/default.yaml";
    scenario = root / "scenarios/push.yaml";
    fs::copy_file(src / "robots/humanoid.yaml", robot);
    fs::copy_file(src / "controllers/default.yaml", controller);
    fs::copy_file(src / "scenarios/push.yaml", scenario);
    model_xml = root / "models/humanoid/humanoid.xml";
  }
  nlohmann::json inputs() const { return scenarioInputs(loadScenario(scenario)); }
};

void appendComment(const fs::path& f, const std::string& comment) {
  std::ofstream(f, std::ios::app) << comment;
}

TEST(JobKey, ChangesWithEveryInputAndOnlyThen) {
  Tree t;
  const nlohmann::json base = t.inputs();
  EXPECT_EQ(t.inputs(), base) << "stable when nothing changes";
  EXPECT_EQ(base["code"], codeVersion());
  EXPECT_EQ(
      base["code"]["commit"].get<std::string>().size() == 40 || base["code"]["commit"] == "unknown",
      true);
  const Job job{.kind = "echo", .params = {{"value", 1}}, .inputs = base, .after = {}};
  const std::string key = job.key();
  EXPECT_EQ(key.size(), 64u);
  // Each input file, changed: its own hash changes, every other stays.
  const std::vector<std::pair<fs::path, std::string>> changes = {
      {t.scenario, "scenario_sha256"},
      {t.robot, "robot_sha256"},
      {t.model_xml, "model_tree_sha256"},
      {t.root / "models/humanoid/new_mesh.stl", "model_tree_sha256"},  // a new file in the tree
      {t.controller, "controller_sha256"}};
  nlohmann::json before = base;
  for (const auto& [file, field] : changes) {
    appendComment(file, file.extension() == ".xml" ? "<!-- x -->\n" : "# x\n");
    const nlohmann::json after = t.inputs();
    for (const auto& [k, v] : after.items()) {
      if (k == field) {
        EXPECT_NE(v, before[k]) << file << " changed: " << k;
      } else {
        EXPECT_EQ(v, before[k]) << file << " changed, yet " << k << " moved";
      }
    }
    Job changed = job;
    changed.inputs = after;
    Job unchanged = job;
    unchanged.inputs = before;
    EXPECT_NE(changed.key(), unchanged.key());
    before = after;
  }
  // A plan file, then its change.
  ScenarioSpec spec = loadScenario(t.scenario);
  const fs::path plan = t.root / "plan.yaml";
  std::ofstream(plan) << "a: 1\n";
  spec.plan_file = plan;
  const auto with_plan = scenarioInputs(spec);
  ASSERT_TRUE(with_plan.contains("plan_sha256"));
  appendComment(plan, "# x\n");
  EXPECT_NE(scenarioInputs(spec)["plan_sha256"], with_plan["plan_sha256"]);
  // The parameters, the kind and the dependencies are in the key too.
  Job p = job;
  p.params["value"] = 2;
  EXPECT_NE(p.key(), key);
  p = job;
  p.kind = "echo2";
  EXPECT_NE(p.key(), key);
  p = job;
  p.after = {"x"};
  EXPECT_NE(p.key(), key);
  EXPECT_EQ(Job::fromJson(job.toJson()).key(), key);
}

Job echo(int value, const nlohmann::json& extra = nlohmann::json::object()) {
  Job j{.kind = "echo", .params = {{"value", value}}, .inputs = {}, .after = {}};
  j.params.update(extra);
  return j;
}

TEST(JobCache, OnlyMissingJobsRun) {
  const JobCache cache(mocca::test::tempDir() / "cache");
  const JobStages stages = {{echo(1), echo(2), echo(3)}, {echo(4)}};
  JobAccounting a = runLocal(cache, stages, 2, false);
  EXPECT_EQ(a.total, 4);
  EXPECT_EQ(a.cached, 0);
  EXPECT_EQ(a.ran, 4);
  EXPECT_TRUE(a.not_done.empty());
  for (int v = 1; v <= 4; ++v) {
    const auto r = cache.result(echo(v).key());
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ((*r)["value"], v);
  }
  a = runLocal(cache, stages, 2, false);
  EXPECT_EQ(a.cached, 4);
  EXPECT_EQ(a.ran, 0);
  fs::remove(cache.dir(echo(2).key()) / "result.json");
  a = runLocal(cache, stages, 1, false);
  EXPECT_EQ(a.cached, 3);
  EXPECT_EQ(a.ran, 1);
  EXPECT_EQ(cache.state(echo(2).key()), JobState::kDone);
}

TEST(JobCache, FailedAndKilledJobsAreReportedAsSuch) {
  const JobCache cache(mocca::test::tempDir() / "cache");
  const Job failing = echo(1, {{"fail", "no such thing"}});
  const Job killed = echo(2, {{"signal", 9}});
  const Job fine = echo(3);
  const JobAccounting a = runLocal(cache, {{failing, killed, fine}}, 2, false);
  EXPECT_EQ(a.ran, 3);
  ASSERT_EQ(a.not_done.size(), 2u);
  EXPECT_EQ(cache.state(failing.key()), JobState::kFailed);
  EXPECT_EQ(cache.problem(failing.key()), "failed: no such thing");
  EXPECT_EQ(cache.state(killed.key()), JobState::kFailed);
  EXPECT_EQ(cache.problem(killed.key()), "failed: killed by signal 9");
  EXPECT_EQ(cache.state(fine.key()), JobState::kDone);
  EXPECT_EQ(cache.problem(fine.key()), "");
  // A job killed where nobody saw it die (a Slurm task): started, no result.
  const Job lost = echo(4);
  cache.put(lost);
  mocca::io::writeJsonFile(cache.dir(lost.key()) / "started.json",
                           {{"host", "n1"}, {"pid", 42}, {"time", "t"}});
  EXPECT_EQ(cache.state(lost.key()), JobState::kStarted);
  EXPECT_NE(cache.problem(lost.key()).find("killed or still running (started on n1, pid 42"),
            std::string::npos);
  EXPECT_EQ(cache.problem(echo(5).key()), "not run");
  // Asked again, the failed ones run again (and fail again, deterministically).
  const JobAccounting b = runLocal(cache, {{failing, killed, fine}}, 2, false);
  EXPECT_EQ(b.cached, 1);
  EXPECT_EQ(b.ran, 2);
}

// The bounds are the roots of (p̂ − p)² = z² p (1 − p) / n.
TEST(Wilson, BoundsSolveTheScoreQuadratic) {
  const double z = 1.959963984540054;
  for (const auto& [k, n] : std::vector<std::pair<int, int>>{
           {1, 10}, {5, 10}, {81, 263}, {97, 100}, {20, 20}, {0, 20}}) {
    const WilsonInterval w = wilsonInterval(k, n);
    const double ph = double(k) / n;
    for (double p : {w.low, w.high}) {
      EXPECT_NEAR((ph - p) * (ph - p), z * z * p * (1 - p) / n, 1e-12) << k << "/" << n;
    }
    EXPECT_LE(w.low, ph);
    EXPECT_GE(w.high, ph);
  }
  // Closed forms at the ends: 0 of n: [0, z²/(n + z²)]; n of n: [n/(n + z²), 1].
  EXPECT_DOUBLE_EQ(wilsonInterval(0, 20).low, 0.0);
  EXPECT_NEAR(wilsonInterval(0, 20).high, z * z / (20 + z * z), 1e-15);
  EXPECT_NEAR(wilsonInterval(20, 20).low, 20 / (20 + z * z), 1e-15);
  EXPECT_DOUBLE_EQ(wilsonInterval(20, 20).high, 1.0);
  // 81 of 263 (a textbook case): [0.2553, 0.3662].
  EXPECT_NEAR(wilsonInterval(81, 263).low, 0.2553, 5e-5);
  EXPECT_NEAR(wilsonInterval(81, 263).high, 0.3662, 5e-5);
}

SweepOptions tinySweep(const fs::path& out) {
  SweepOptions o;
  o.out_dir = out;
  o.directions = 2;
  o.bisections = 1;
  o.duration_s = 1.5;
  o.progress = false;
  return o;
}

// The jobs' merge writes what the sequential sweep writes, byte for byte; a missing job is named.
TEST(PushSweepJobs, MergeIsTheSequentialSweep) {
  const fs::path dir = mocca::test::tempDir();
  const ScenarioSpec spec = loadScenario(mocca::sourceDir() / "scenarios/push.yaml");
  const nlohmann::json seq = pushSweep(spec, tinySweep(dir / "seq"));
  const JobCache cache(dir / "cache");
  // Nothing run yet: every job is reported missing, nothing passes.
  const nlohmann::json none = mergePushSweep(spec, tinySweep(dir / "none"), cache);
  EXPECT_FALSE(none["success"].get<bool>());
  ASSERT_EQ(none["failed_jobs"].size(), 3u);
  EXPECT_EQ(none["failed_jobs"][0]["what"], "the unpushed run");
  EXPECT_EQ(none["failed_jobs"][1]["problem"], "not run");
  const JobStages stages = pushSweepJobs(spec, tinySweep(dir / "jobs"));
  ASSERT_EQ(stages.size(), 2u);
  EXPECT_EQ(stages[0].size(), 1u);
  EXPECT_EQ(stages[1].size(), 2u);
  const JobAccounting a = runLocal(cache, stages, 2, false);
  EXPECT_EQ(a.ran, 3);
  const nlohmann::json jobs = mergePushSweep(spec, tinySweep(dir / "jobs"), cache);
  EXPECT_EQ(jobs, seq);
  EXPECT_EQ(slurp(dir / "jobs/metrics.json"), slurp(dir / "seq/metrics.json"));
  EXPECT_EQ(slurp(dir / "jobs/sweep.csv"), slurp(dir / "seq/sweep.csv"));
  EXPECT_EQ(runLocal(cache, stages, 2, false).cached, 3);
  // A direction's job lost: the merge names it, the rest stays.
  fs::remove(cache.dir(stages[1][1].key()) / "result.json");
  const nlohmann::json lost = mergePushSweep(spec, tinySweep(dir / "lost"), cache);
  EXPECT_EQ(lost["status"], "incomplete: 1 jobs without a result (failed_jobs)");
  ASSERT_EQ(lost["failed_jobs"].size(), 1u);
  EXPECT_EQ(lost["failed_jobs"][0]["key"], stages[1][1].key());
  EXPECT_EQ(lost["directions"][0], seq["directions"][0]);
}

TEST(MonteCarlo, DrawsAreSeededInRangeAndRecorded) {
  const ScenarioSpec spec = loadScenario(mocca::sourceDir() / "scenarios/push.yaml");
  MonteCarloOptions o;
  o.runs = 50;
  const JobStages a = monteCarloJobs(spec, o), b = monteCarloJobs(spec, o);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(a[0].size(), 50u);
  std::set<std::uint64_t> seeds;
  for (std::size_t i = 0; i < a[0].size(); ++i) {
    EXPECT_EQ(a[0][i].key(), b[0][i].key()) << "the same seed, the same jobs";
    const auto& d = a[0][i].params["draw"];
    seeds.insert(d["seed"].get<std::uint64_t>());
    EXPECT_EQ(d["seed"].get<std::uint64_t>(), monteCarloSeed(o.seed, static_cast<int>(i)));
    const double m = d["controller_mass_scale"].get<double>();
    EXPECT_TRUE(m >= 0.95 && m <= 1.05) << m;
    EXPECT_LE(std::abs(d["com_offset_x_m"].get<double>()), 0.01);
    const double f = d["ground_friction"].get<double>();
    EXPECT_TRUE(f >= 0.6 && f <= 1.0) << f;
    EXPECT_LE(std::abs(d["push_start_s"].get<double>() - spec.world.pushes[0].start_s), 0.1);
  }
  EXPECT_EQ(seeds.size(), 50u);
  o.seed = 2;
  EXPECT_NE(monteCarloJobs(spec, o)[0][0].key(), a[0][0].key());
  // A joint-PD scenario has no controller model to perturb.
  const fs::path pd_file = mocca::test::writeYaml(
      "pd", "name: pd\nrobot: " + (mocca::sourceDir() / "robots/humanoid.yaml").string() +
                "\nduration_s: 0.2\ncontroller:\n  type: joint_pd\n  gains:\n"
                "    - joints: \".*\"\n      kp: 100\n      kd: 4\n");
  EXPECT_THROW(monteCarloJobs(loadScenario(pd_file), o), mocca::InputError);
}

}  // namespace
