// The kitchenmap command as scripts use it: outputs, exit codes, one-line errors, atomic files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "core/cloud_io.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

struct Outcome {
  int exit_code;
  std::string out;
  std::string err;
};

Outcome run(const std::string& args) {
  test::ScratchDir io;
  const std::string command = std::string(KITCHENMAP_EXE) + " " + args + " >" + io.file("out") + " 2>" + io.file("err") + " </dev/null";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, test::readText(io.file("out")), test::readText(io.file("err"))};
}

int lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

TEST(Cli, InfoPrintsJson) {
  const Outcome o = run("info --json " + test::sharedData("real/table_scene_mug_stereo_textured.pcd"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["points"], 307200);
  EXPECT_EQ(j["finite_points"], 307200 - 97920);
  EXPECT_EQ(j["height"], 480);
}

TEST(Cli, FilterWritesTheInliers) {
  test::ScratchDir d;
  const Outcome o = run("filter --quiet --k 50 --stddev 1.0 " + test::sharedData("pcl-oracles/bunny.pcd") + " " + d.file("f.pcd"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(o.err.empty()) << "--quiet: " << o.err;
  EXPECT_EQ(readCloud(d.file("f.pcd")).size(), 352u);
}

TEST(Cli, ConfigFileAndPrintConfig) {
  test::ScratchDir d;
  test::writeText(d.file("c.toml"), "[filter]\nk = 7\nstddev = 2.5\n[normals]\nk = 9\n");
  Outcome o = run("filter --config " + d.file("c.toml") + " --print-config in.pcd out.pcd");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto printed = nlohmann::json::parse(o.out);
  EXPECT_EQ(printed["filter"]["k"], 7) << o.out;
  EXPECT_EQ(printed["filter"]["stddev"], 2.5) << o.out;
  EXPECT_FALSE(printed.contains("normals")) << "only the chosen command's options: " << o.out;
  // The printed JSON is itself a config file; the command line overrides it.
  test::writeText(d.file("c.json"), o.out);
  o = run("filter --config " + d.file("c.json") + " --stddev 3 --print-config in.pcd out.pcd");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out)["filter"]["k"], 7) << o.out;
  EXPECT_EQ(nlohmann::json::parse(o.out)["filter"]["stddev"], 3.0) << o.out;
  EXPECT_EQ(run("filter --config /no/such/config.toml a.pcd b.pcd").exit_code, 2);
  // A list option prints as a JSON list.
  o = run("train --print-config meshes -o model.json");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out)["train"]["noise"], nlohmann::json::parse("[0, 0.001, 0.003]")) << o.out;
  test::writeText(d.file("bad.json"), "{\"filter\": {\"k\": 7,,}}");
  o = run("filter --config " + d.file("bad.json") + " a.pcd b.pcd");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("bad.json"), std::string::npos) << o.err;
}

TEST(Cli, MissingInputIsExitTwoWithOneLine) {
  test::ScratchDir d;
  const Outcome o = run("filter /no/such/cloud.pcd " + d.file("f.pcd"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("/no/such/cloud.pcd"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(d.file("f.pcd")));
}

TEST(Cli, BadUsageIsExitTwo) {
  EXPECT_EQ(run("filter --no-such-option a b").exit_code, 2);
  EXPECT_EQ(run("no-such-command").exit_code, 2);
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("filter --help").exit_code, 0);
}

TEST(Cli, AFailedRunNeverReplacesGoodOutput) {
  test::ScratchDir d;
  const std::string out = d.file("f.pcd");
  ASSERT_EQ(run("filter -q " + test::sharedData("pcl-oracles/bunny.pcd") + " " + out).exit_code, 0);
  const std::string good = test::readText(out);
  const std::string real = test::readText(test::sharedData("real/table_scene_lms400.pcd"));
  test::writeText(d.file("cut.pcd"), real.substr(0, real.size() / 2));
  const Outcome o = run("filter -q " + d.file("cut.pcd") + " " + out);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("cut.pcd"), std::string::npos);
  EXPECT_EQ(test::readText(out), good);
  for (const auto& entry : std::filesystem::directory_iterator(d.path()))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
}

TEST(Cli, UnwritableOutputIsExitTwo) {
  const Outcome o = run("filter -q " + test::sharedData("pcl-oracles/bunny.pcd") + " /proc/kitchenmap-cannot-write.pcd");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
}

TEST(Cli, AlignPcaWritesATransform) {
  test::ScratchDir d;
  const Outcome o = run("align-pca -q --json --out " + d.file("t.txt") + " " + test::sharedData("pcl-oracles/bun0.pcd") + " " +
                        test::sharedData("pcl-oracles/bun0.pcd"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_NEAR(j["transform"][0][0].get<double>(), 1.0, 1e-6);
  EXPECT_GT(j["overlap"].get<double>(), 0.99);
  EXPECT_EQ(lines(test::readText(d.file("t.txt"))), 4);
}

TEST(Cli, RegisterPrintsJsonAndWritesTheTransform) {
  test::ScratchDir d;
  const std::string bunny = test::sharedData("registration/bunny/");
  const Outcome o = run("register --quiet --json " + bunny + "bun045.ply " + bunny + "bun000.ply --out " + d.file("t.txt"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["status"], "ok");
  for (const char* key : {"fitness", "rmse", "iterations", "seconds", "transform"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["transform"].size(), 4u);
  EXPECT_GT(j["fitness"].get<double>(), 0.5);
  // The written file holds the printed transform; as --init it is a start that stays put.
  const Outcome again = run("register --quiet --json " + bunny + "bun045.ply " + bunny + "bun000.ply --init " + d.file("t.txt"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto k = nlohmann::json::parse(again.out);
  for (int r = 0; r < 3; ++r)
    EXPECT_NEAR(k["transform"][r][3].get<double>(), j["transform"][r][3].get<double>(), 1e-4);
}

TEST(Cli, RegisterWithoutOverlapIsExitThreeAndWritesNothing) {
  test::ScratchDir d;
  const CloudData bunny = readCloud(test::sharedData("registration/bunny/bun000.ply"));
  std::vector<bool> top(bunny.size()), bottom(bunny.size());
  float lo = INFINITY, hi = -INFINITY;
  for (const Point& p : bunny.cloud) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
  for (std::size_t i = 0; i < bunny.size(); ++i) {
    top[i] = bunny.cloud[i].y > lo + 0.67f * (hi - lo);
    bottom[i] = bunny.cloud[i].y < lo + 0.33f * (hi - lo);
  }
  writeCloud(d.file("top.pcd"), selectPoints(bunny, top));
  writeCloud(d.file("bottom.pcd"), selectPoints(bunny, bottom));
  const Outcome o = run("register --quiet --json " + d.file("top.pcd") + " " + d.file("bottom.pcd") + " --out " + d.file("t.txt"));
  EXPECT_EQ(o.exit_code, 3) << o.out << o.err;
  EXPECT_NE(nlohmann::json::parse(o.out)["status"], "ok");
  EXPECT_FALSE(std::filesystem::exists(d.file("t.txt")));
}

// resample's figures add up: every guess becomes a point, is merged into another's or is dropped
// (the unbacked among the dropped), and the file holds the points it reports.
TEST(Cli, ResampleReportsWhereEveryGuessWent) {
  test::ScratchDir d;
  const Outcome o = run("resample --quiet --json --step 0.005 " + test::sharedData("pcl-oracles/bunny.pcd") + " " + d.file("r.pcd"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  const long guesses = j["grid_points"].get<long>() + j["hole_points"].get<long>();
  EXPECT_EQ(guesses, j["points"].get<long>() + j["merged"].get<long>() + j["dropped"].get<long>()) << o.out;
  EXPECT_LE(j["unbacked"].get<long>(), j["dropped"].get<long>()) << o.out;
  EXPECT_EQ(long(readCloud(d.file("r.pcd")).size()), j["points"].get<long>());
  EXPECT_GT(j["points"].get<long>(), 100) << o.out;
}

TEST(Cli, MergeASessionWithoutManifest) {
  test::ScratchDir d;
  std::filesystem::create_directories(d.file("session"));
  for (const char* scan : {"bun000.ply", "bun045.ply"})
    std::filesystem::copy_file(test::sharedData(std::string("registration/bunny/") + scan), d.file(std::string("session/") + scan));
  const Outcome o = run("merge --quiet --json " + d.file("session") + " -o " + d.file("out"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out)["merged"], 2);
  const auto poses = nlohmann::json::parse(test::readText(d.file("out/poses.json")));
  EXPECT_EQ(poses["scans"][1]["file"], "bun045.ply");
  EXPECT_EQ(poses["scans"][1]["status"], "ok");
  EXPECT_GT(readCloud(d.file("out/model.pcd")).size(), 1000u);
  const Outcome missing = run("merge " + d.file("nothing") + " -o " + d.file("out2"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(lines(missing.err), 1) << missing.err;
}

TEST(Cli, SimulateASessionAndEvaluateAMapAgainstIt) {
  test::ScratchDir d;
  const Outcome o = run("simulate --quiet --json -o " + d.file("s") + " --views 3 --columns 80 --rows 60 --hide-poses --seed 4");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out)["views"], 3);
  const auto session = nlohmann::json::parse(test::readText(d.file("s/session.json")));
  ASSERT_EQ(session["scans"].size(), 3u);
  EXPECT_TRUE(session["scans"][0]["sensor_pose"].is_null());
  EXPECT_GT(readCloud(d.file("s/scan_001.pcd")).size(), 1000u);
  test::writeText(d.file("empty.json"), R"({"frame": "world", "furniture": [], "objects": []})");
  const Outcome scored = run("evaluate --json " + d.file("s/ground_truth.json") + " " + d.file("empty.json"));
  ASSERT_EQ(scored.exit_code, 0) << scored.err;
  EXPECT_EQ(nlohmann::json::parse(scored.out)["score"], 0.0);
  const Outcome not_a_map = run("evaluate " + d.file("s/ground_truth.json") + " " + d.file("s/session.json"));
  EXPECT_EQ(not_a_map.exit_code, 2);
  EXPECT_EQ(lines(not_a_map.err), 1) << not_a_map.err;
  EXPECT_NE(not_a_map.err.find("session.json"), std::string::npos);
}

TEST(Cli, SegmentKeepsTheInputLayoutInItsLabels) {
  test::ScratchDir d;
  const std::string in = test::sharedData("real/table_scene_mug_stereo_textured.pcd");
  const Outcome o = run("segment --quiet --json --tabletop " + in + " -o " + d.file("out"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto figures = nlohmann::json::parse(o.out);
  EXPECT_EQ(figures["tables"], 1);
  EXPECT_GE(figures["objects"].get<int>(), 1);  // the mug
  const CloudData labels = readCloud(d.file("out/labels.pcd"));
  EXPECT_EQ(labels.width, 640u);
  EXPECT_EQ(labels.height, 480u);
  EXPECT_EQ(labels.dropped_nonfinite, 97920u);
  ASSERT_TRUE(labels.fields.label);
  const auto doc = nlohmann::json::parse(test::readText(d.file("out/segments.json")));
  EXPECT_EQ(doc["format"], "kitchenmap-semantic-map/1");
  EXPECT_EQ(doc["furniture"][0]["class"], "table");
  EXPECT_EQ(doc["objects"][0]["class"], "unknown");
  EXPECT_EQ(doc["objects"][0]["on"], doc["furniture"][0]["id"]);
}

TEST(Cli, MakeMeshesTrainAndClassify) {
  test::ScratchDir d;
  Outcome o = run("make-meshes --quiet --json --per-class 2 -o " + d.file("meshes"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out)["meshes"], 12);
  EXPECT_TRUE(std::filesystem::exists(d.file("meshes/mug/mug_001.ply")));
  o = run("train --quiet --json --views 1 --cut-views 1 --noise 0.001 --pairs 2000 --folds 2 " + d.file("meshes") + " -o " + d.file("model.json"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto trained = nlohmann::json::parse(o.out);
  EXPECT_EQ(trained["classes"].size(), 6u);
  EXPECT_EQ(trained["samples"], 12 * 2);
  EXPECT_EQ(trained["top_out_of_view"]["samples"], 12);  // one cut-off view per mesh, no whole surface
  // Any object's points classify into one of the classes, with a full ranking: the bunny's.
  o = run("classify --json " + d.file("model.json") + " " + test::sharedData("pcl-oracles/bun0.pcd"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto c = nlohmann::json::parse(o.out);
  ASSERT_EQ(c["ranking"].size(), 6u);
  EXPECT_EQ(c["class"], c["ranking"][0][0]);
  double sum = 0;
  for (const auto& r : c["ranking"]) sum += r[1].get<double>();
  EXPECT_NEAR(sum, 1.0, 1e-6);
  o = run("classify --json --top-out-of-view " + d.file("model.json") + " " + test::sharedData("pcl-oracles/bun0.pcd"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out)["ranking"].size(), 6u);
  // Bad input: one line, exit 2.
  o = run("classify " + d.file("missing.json") + " " + test::sharedData("pcl-oracles/bun0.pcd"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  o = run("train --quiet " + d.file("meshes/mug") + " -o " + d.file("bad.json"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(d.file("bad.json")));
}

TEST(Cli, SameObjectSaysNoForAnotherObjectAndNamesABadMesh) {
  // The bunny is not the mug: a verdict, not an error.
  Outcome o = run("same-object --quiet --json --views 4 " + test::sharedData("meshes/mug/mujoco_mug_cm.obj") + " " +
                  test::sharedData("pcl-oracles/bun0.pcd"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto verdict = nlohmann::json::parse(o.out);
  EXPECT_FALSE(verdict["same_object"].get<bool>());
  EXPECT_GT(verdict["score"].get<double>(), verdict["threshold"].get<double>());
  EXPECT_EQ(verdict["observation_to_mesh"].size(), 4u);
  test::ScratchDir d;
  o = run("same-object " + d.file("missing.obj") + " " + test::sharedData("pcl-oracles/bun0.pcd"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("missing.obj"), std::string::npos) << o.err;
}

bool toolAccepts(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()) == 0; }

TEST(Cli, MapTheDemoSessionIntoEveryExport) {
  test::ScratchDir d;
  // One option from a JSON config file: OUT and its parent are created.
  test::writeText(d.file("map.json"), "{\"map\": {\"obstacle-resolution\": 0.1}}");
  const Outcome o = run("map --quiet --json --config " + d.file("map.json") + " -o " + d.file("maps/demo"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto figures = nlohmann::json::parse(o.out);
  EXPECT_EQ(figures["scans"], 6);
  EXPECT_EQ(figures["frame"], "world");
  const auto map = nlohmann::json::parse(test::readText(d.file("maps/demo/semantic_map.json")));
  EXPECT_EQ(map["format"], "kitchenmap-semantic-map/1");
  ASSERT_EQ(map["scans"].size(), 6u);
  EXPECT_EQ(map["scans"][0]["status"], "ok");
  EXPECT_EQ(map["obstacles"]["octomap"], "obstacles.bt");
  // The effective configuration, config file and defaults alike, is in the provenance.
  EXPECT_EQ(map["provenance"]["config"]["obstacle-resolution"], 0.1);
  EXPECT_EQ(map["provenance"]["config"]["model-voxel"], 0.005);
  EXPECT_EQ(map["obstacles"]["resolution"], 0.1);
  for (const auto& object : map["objects"]) {
    EXPECT_NE(object["class"], "unknown");  // classified with data/object_model.json
    EXPECT_EQ(object["ranking"].size(), 6u);
  }
  const CloudData model = readCloud(d.file("maps/demo/model.pcd"));
  EXPECT_GT(model.size(), 10000u);
  ASSERT_TRUE(model.fields.label);
  for (const char* file : {"poses.json", "obstacles.bt", "kitchen.urdf", "plan.svg", "plan.png", "report.md"})
    EXPECT_TRUE(std::filesystem::exists(d.file(std::string("maps/demo/") + file))) << file;
  EXPECT_EQ(test::readText(d.file("maps/demo/plan.png")).substr(1, 3), "PNG");
  for (const auto& part : map["furniture"]) {
    if (part.contains("mesh")) {
      EXPECT_TRUE(std::filesystem::exists(d.file("maps/demo/" + part["mesh"].get<std::string>())));
    }
  }
  for (const auto& object : map["objects"]) EXPECT_TRUE(std::filesystem::exists(d.file("maps/demo/" + object["mesh"].get<std::string>())));
  // The chairs and the table's legs are among the obstacles (the demo's fronts are another matter:
  // 3 coarse camera views).
  const Outcome scored = run("evaluate --json " + test::projectData("demo_session/ground_truth.json") + " " +
                             d.file("maps/demo/semantic_map.json"));
  ASSERT_EQ(scored.exit_code, 0) << scored.err;
  EXPECT_EQ(nlohmann::json::parse(scored.out)["obstacle_recall"], 1.0) << scored.out;
  // The planners' own tools read the exports (Debian's liburdfdom-tools and octomap-tools).
  EXPECT_TRUE(toolAccepts("check_urdf " + d.file("maps/demo/kitchen.urdf")));
  EXPECT_TRUE(toolAccepts("convert_octree " + d.file("maps/demo/obstacles.bt") + " " + d.file("obstacles.ot")));
}

TEST(Cli, AMapRunThatFailsLeavesThePreviousOutputAsItWas) {
  test::ScratchDir d;
  std::filesystem::create_directories(d.file("out"));
  test::writeText(d.file("out/semantic_map.json"), "previous");
  // A session whose scan file is corrupt: exit 2, one line naming the file, OUT untouched.
  std::filesystem::create_directories(d.file("session"));
  test::writeText(d.file("session/session.json"),
                  R"({"format": "kitchenmap-session/1", "units": "m", "scans": [{"file": "scan_000.pcd"}]})");
  test::writeText(d.file("session/scan_000.pcd"), "VERSION 0.7\nFIELDS x y z\n");
  Outcome o = run("map --quiet " + d.file("session") + " -o " + d.file("out"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("scan_000.pcd"), std::string::npos) << o.err;
  EXPECT_EQ(test::readText(d.file("out/semantic_map.json")), "previous");
  // A missing scan file and an empty session are bad input too.
  std::filesystem::remove(d.file("session/scan_000.pcd"));
  EXPECT_EQ(run("map --quiet " + d.file("session") + " -o " + d.file("out")).exit_code, 2);
  test::writeText(d.file("session/session.json"), R"({"format": "kitchenmap-session/1", "units": "m", "scans": []})");
  EXPECT_EQ(run("map --quiet " + d.file("session") + " -o " + d.file("out")).exit_code, 2);
  EXPECT_EQ(test::readText(d.file("out/semantic_map.json")), "previous");
  for (const auto& entry : std::filesystem::directory_iterator(d.path()))
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
}

TEST(Cli, AcquireTheDemoSession) {
  test::ScratchDir d;
  const Outcome o = run("acquire -q -o " + d.file("out"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto summary = nlohmann::json::parse(test::readText(d.file("out/acquisition.json")));
  ASSERT_EQ(summary["scans"].size(), 6u);
  for (const auto& scan : summary["scans"]) {
    EXPECT_GT(scan["points"].get<int>(), 1000);
    EXPECT_LT(scan["points"].get<int>(), scan["file_points"].get<int>());
    EXPECT_TRUE(std::filesystem::exists(d.file("out/" + scan["acquired"].get<std::string>())));
  }
}

}  // namespace
}  // namespace kitchenmap
