// `vantage batch`: each row writes the files `vantage audit` writes for the same plan and options,
// a broken row fails alone, shards merged give the unsharded summary, manifest errors are named.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/io/obj_writer.hpp"
#include "vantage/report/view3d.hpp"

using namespace vantage;
using nlohmann::json;
using vantage::testing::run_cli;
using vantage::testing::run_shell;
using vantage::testing::slurp;
namespace fs = std::filesystem;

namespace {

// A 100 m plane with a 16 m block; four plans of 4 waypoints at different places and heights.
struct Scene {
  std::string dir, site;
};

Scene make_scene(const std::string& name) {
  Scene s;
  s.dir = vantage::testing::temp_dir(name);
  auto mesh = vantage::testing::plane_mesh(-50, -50, 100, 4);
  vantage::testing::add_box(mesh, Vec3(-8, -8, 0), Vec3(8, 8, 12));
  io::write_obj(s.dir + "/block.obj", mesh);
  for (int p = 1; p <= 4; ++p) {
    std::ofstream wps(s.dir + "/p" + std::to_string(p) + ".csv");
    wps << "x,y,z\n";
    for (int k = 0; k < 4; ++k) wps << -30 + 20 * k << "," << -20 + 10 * p << "," << 20 + 5 * p << "\n";
  }
  s.site = "--mesh " + s.dir + "/block.obj --resolution 2";
  return s;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// coverage.json without the keys that time the run.
json without_timing(json j) {
  if (j.is_object()) {
    for (const char* k : {"seconds", "trace_seconds", "total_seconds", "started", "elapsed_s"}) j.erase(k);
    for (auto& [k, v] : j.items()) v = without_timing(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = without_timing(v);
  }
  return j;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(slurp(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (std::size_t k = 0; k < line.size(); ++k) {
      const char c = line[k];
      if (c == '"' && quoted && k + 1 < line.size() && line[k + 1] == '"') cells.back() += '"', ++k;
      else if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) cells.emplace_back();
      else cells.back() += c;
    }
    rows.push_back(cells);
  }
  return rows;
}

// The summary without its seconds column (index 7), for comparing runs.
std::vector<std::vector<std::string>> without_seconds(std::vector<std::vector<std::string>> rows) {
  for (auto& r : rows)
    if (r.size() > 7) r.erase(r.begin() + 7);
  return rows;
}

}  // namespace

TEST(BatchCli, RowsWriteTheAuditsFilesAndABrokenRowFailsAlone) {
  const Scene s = make_scene("batch_rows");
  write(s.dir + "/manifest.csv",
        "id,plan,camera_fov,closed\n"
        "a,p1.csv,,\n"
        "b,p2.csv,80,true\n"
        "missing,nope.csv,,\n"
        "badfov,p3.csv,200,\n"
        "d,p4.csv,,no\n");
  const auto r = run_cli("batch " + s.dir + "/manifest.csv " + s.site + " --out " + s.dir + "/out --camera-fov 60", s.dir);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;  // some rows failed
  // Each good row equals `vantage audit` run alone with the same options.
  const std::vector<std::pair<std::string, std::string>> alone = {{"a", "--plan " + s.dir + "/p1.csv --camera-fov 60"},
                                                                  {"b", "--plan " + s.dir + "/p2.csv --camera-fov 80 --closed"},
                                                                  {"d", "--plan " + s.dir + "/p4.csv --camera-fov 60"}};
  for (const auto& [id, args] : alone) {
    const auto a = run_cli("audit " + s.site + " " + args + " --out " + s.dir + "/alone_" + id, s.dir);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    const json batch = json::parse(slurp(s.dir + "/out/" + id + "/coverage.json"));
    EXPECT_EQ(without_timing(batch), without_timing(json::parse(slurp(s.dir + "/alone_" + id + "/coverage.json")))) << id;
    EXPECT_EQ(slurp(s.dir + "/out/" + id + "/coverage.png"), slurp(s.dir + "/alone_" + id + "/coverage.png")) << id;
    for (const char* f : {"coverage.tif", "holes.geojson", "report.html"})
      EXPECT_TRUE(fs::exists(s.dir + "/out/" + id + "/" + f));
    // A row writes no 3D view unless asked (--view3d); the audit alone does.
    EXPECT_FALSE(fs::exists(s.dir + "/out/" + id + "/view3d.html")) << id;
    EXPECT_EQ(fs::exists(s.dir + "/alone_" + id + "/view3d.html"), report::view3d_available()) << id;
  }
  write(s.dir + "/one.csv", "id,plan\na,p1.csv\n");
  const auto asked = run_cli("batch " + s.dir + "/one.csv " + s.site + " --out " + s.dir + "/asked -q --view3d", s.dir);
  ASSERT_EQ(asked.exit_code, 0) << asked.err;
  EXPECT_EQ(fs::exists(s.dir + "/asked/a/view3d.html"), report::view3d_available());
  // The plans differ, so the rows do: the batch did not audit one plan five times.
  EXPECT_NE(without_timing(json::parse(slurp(s.dir + "/out/a/coverage.json")))["coverage"],
            without_timing(json::parse(slurp(s.dir + "/out/d/coverage.json")))["coverage"]);
  EXPECT_FALSE(fs::exists(s.dir + "/out/missing")) << "a failed row leaves no partial output";
  EXPECT_FALSE(fs::exists(s.dir + "/out/badfov"));
  const auto rows = csv_rows(s.dir + "/out/summary.csv");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"id", "status", "coverage", "covered_area_m2", "holes", "unsafe_legs",
                                               "gsd_p95_cm", "seconds", "message"}));
  const std::vector<std::string> ids = {"a", "b", "missing", "badfov", "d"}, status = {"ok", "ok", "error", "error", "ok"};
  for (std::size_t k = 0; k < ids.size(); ++k) {
    EXPECT_EQ(rows[k + 1][0], ids[k]);
    EXPECT_EQ(rows[k + 1][1], status[k]) << rows[k + 1][8];
  }
  EXPECT_NE(rows[3][8].find("nope.csv"), std::string::npos) << rows[3][8];
  EXPECT_NE(rows[4][8].find("--camera-fov"), std::string::npos) << rows[4][8];
  // The summary's numbers are the row's coverage.json.
  const json b = json::parse(slurp(s.dir + "/out/b/coverage.json"));
  EXPECT_NEAR(std::stod(rows[2][2]), b["coverage"].get<double>(), 1e-6);
  const json summary = json::parse(slurp(s.dir + "/out/summary.json"));
  EXPECT_EQ(summary["failed"], 2);
  EXPECT_EQ(summary["succeeded"], 3);
  EXPECT_EQ(summary["manifest_rows"], 5);
}

TEST(BatchCli, ShardsMergedEqualTheUnshardedSummary) {
  const Scene s = make_scene("batch_shards");
  write(s.dir + "/m.csv", "id,plan\np1,p1.csv\np2,p2.csv\np3,p3.csv\np4,p4.csv\nbroken,none.csv\n");
  const std::string base = "batch " + s.dir + "/m.csv " + s.site + " -q ";
  ASSERT_EQ(run_cli(base + "--out " + s.dir + "/all", s.dir).exit_code, 3);
  // Shard 0 by option, shard 1 as Slurm's array task 1 of 2, shard 2 as an AWS array index.
  const auto r0 = run_cli(base + "--out " + s.dir + "/sh --shard 0/3", s.dir);
  EXPECT_EQ(r0.exit_code, 0) << r0.err;  // rows 0 and 3 are good
  const auto r1 = run_shell(
      "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=3 " + std::string(VANTAGE_CLI_PATH) + " " + base + "--out " + s.dir + "/sh",
      s.dir);
  EXPECT_EQ(r1.exit_code, 3) << r1.err;  // rows 1 and 4: 4 is broken
  // Before the last shard ran, the merge names what is missing and writes nothing.
  const auto early = run_cli("batch --merge " + s.dir + "/sh", s.dir);
  EXPECT_EQ(early.exit_code, 2);
  EXPECT_NE(early.err.find("shard(s) 2 of 3"), std::string::npos) << early.err;
  EXPECT_FALSE(fs::exists(s.dir + "/sh/summary.csv"));
  const auto r2 = run_shell(
      "AWS_BATCH_JOB_ARRAY_INDEX=2 " + std::string(VANTAGE_CLI_PATH) + " " + base + "--shard-count 3 --out " + s.dir + "/sh",
      s.dir);
  EXPECT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_TRUE(fs::exists(s.dir + "/sh/summary-1-of-3.csv"));
  const auto merged = run_cli("batch --merge " + s.dir + "/sh", s.dir);
  EXPECT_EQ(merged.exit_code, 3) << merged.err;  // one row failed
  EXPECT_EQ(without_seconds(csv_rows(s.dir + "/sh/summary.csv")), without_seconds(csv_rows(s.dir + "/all/summary.csv")));
  for (const char* id : {"p1", "p2", "p3", "p4"})
    EXPECT_EQ(without_timing(json::parse(slurp(s.dir + "/sh/" + id + "/coverage.json"))),
              without_timing(json::parse(slurp(s.dir + "/all/" + id + "/coverage.json"))))
        << id;
}

TEST(BatchCli, ManifestAndOptionErrorsAreNamedBeforeAnyRowRuns) {
  const Scene s = make_scene("batch_errors");
  const std::string base = "batch " + s.site + " --out " + s.dir + "/out ";
  const auto run = [&](const std::string& manifest, const std::string& extra = "") {
    write(s.dir + "/m.csv", manifest);
    return run_cli(base + s.dir + "/m.csv " + extra, s.dir);
  };
  auto r = run("id,plan,camera_fvo\na,p1.csv,60\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("column \"camera_fvo\" is not an option of vantage audit"), std::string::npos) << r.err;
  r = run("id,plan,mesh\na,p1.csv,x.obj\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("column \"mesh\" is a site or run option"), std::string::npos) << r.err;
  r = run("id,plan\na,p1.csv\na,p2.csv\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("m.csv:3: id \"a\" is used by an earlier row"), std::string::npos) << r.err;
  r = run("id,plan\na,p1.csv,extra\n");
  EXPECT_NE(r.err.find("m.csv:2: 3 fields, the header has 2"), std::string::npos) << r.err;
  r = run("id,plan\n../up,p1.csv\n");
  EXPECT_NE(r.err.find("cannot name a folder"), std::string::npos) << r.err;
  r = run("plan\np1.csv\n");
  EXPECT_NE(r.err.find("no \"id\" column"), std::string::npos) << r.err;
  r = run("id,plan\na,p1.csv\n", "--camera-fvo 60");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--camera-fvo is not an option of vantage audit"), std::string::npos) << r.err;
  r = run("id,plan\na,p1.csv\n", "--shard 3/3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not a shard"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(s.dir + "/out/a")) << "nothing ran";
  // Every row failing: exit 2, and the summary says why for each.
  r = run("id,plan\nx,none1.csv\ny,none2.csv\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no row of"), std::string::npos) << r.err;
  EXPECT_EQ(csv_rows(s.dir + "/out/summary.csv").size(), 3u);
  // A site that cannot be loaded fails every row with its message, and the summary says so.
  write(s.dir + "/m.csv", "id,plan\na,p1.csv\nb,p2.csv\n");
  r = run_cli("batch --mesh " + s.dir + "/nope.obj --out " + s.dir + "/out2 " + s.dir + "/m.csv", s.dir);
  EXPECT_EQ(r.exit_code, 2);
  const auto rows = csv_rows(s.dir + "/out2/summary.csv");
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k][1], "error");
    EXPECT_NE(rows[k][8].find("nope.obj"), std::string::npos) << rows[k][8];
  }
}

TEST(BatchCli, RowsAtTheirOwnResolutionMatchAuditAtIt) {
  const Scene s = make_scene("batch_resolution");
  write(s.dir + "/m.csv", "id,plan,resolution\nfine,p1.csv,1\ncoarse,p1.csv,\n");
  const auto r =
      run_cli("batch " + s.dir + "/m.csv --mesh " + s.dir + "/block.obj --resolution 4 -q --out " + s.dir + "/out", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto& [id, res] : std::vector<std::pair<std::string, std::string>>{{"fine", "1"}, {"coarse", "4"}}) {
    const auto a = run_cli("audit --mesh " + s.dir + "/block.obj --resolution " + res + " --plan " + s.dir + "/p1.csv -q --out " +
                               s.dir + "/alone_" + id,
                           s.dir);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    EXPECT_EQ(without_timing(json::parse(slurp(s.dir + "/out/" + id + "/coverage.json"))),
              without_timing(json::parse(slurp(s.dir + "/alone_" + id + "/coverage.json"))))
        << id;
  }
}

TEST(BatchCli, OptimizeAndFillGapsRowsMatchTheirCommands) {
  const Scene s = make_scene("batch_commands");
  write(s.dir + "/m.csv",
        "id,command,plan,max_evaluations,target_coverage,zmax\n"
        "opt,optimize,p1.csv,30,,60\n"
        "fill,fill-gaps,p2.csv,,0.6,\n"
        "wrong,audit,p3.csv,,,60\n");
  const auto r = run_cli("batch " + s.dir + "/m.csv " + s.site + " -q --out " + s.dir + "/out --camera-fov 70", s.dir);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const auto opt = run_cli("optimize " + s.site + " --plan " + s.dir +
                               "/p1.csv --max-evaluations 30 --zmax 60 --camera-fov 70 -q --out " + s.dir + "/alone_opt",
                           s.dir);
  ASSERT_EQ(opt.exit_code, 0) << opt.err;
  const auto fill = run_cli("plan fill-gaps " + s.site + " --plan " + s.dir +
                                "/p2.csv --target-coverage 0.6 --camera-fov 70 -q --out " + s.dir + "/alone_fill",
                            s.dir);
  ASSERT_EQ(fill.exit_code, 0) << fill.err;
  EXPECT_EQ(without_timing(json::parse(slurp(s.dir + "/out/opt/optimize.json"))),
            without_timing(json::parse(slurp(s.dir + "/alone_opt/optimize.json"))));
  EXPECT_EQ(slurp(s.dir + "/out/opt/optimized.csv"), slurp(s.dir + "/alone_opt/optimized.csv"));
  EXPECT_EQ(without_timing(json::parse(slurp(s.dir + "/out/fill/fill_gaps.json"))),
            without_timing(json::parse(slurp(s.dir + "/alone_fill/fill_gaps.json"))));
  EXPECT_EQ(slurp(s.dir + "/out/fill/waypoints.csv"), slurp(s.dir + "/alone_fill/waypoints.csv"));
  const auto rows = csv_rows(s.dir + "/out/summary.csv");
  ASSERT_EQ(rows.size(), 4u);
  const json o = json::parse(slurp(s.dir + "/out/opt/optimize.json"));
  EXPECT_NEAR(std::stod(rows[1][2]), o["after"]["coverage"].get<double>(), 1e-6);
  EXPECT_EQ(rows[1][4], "");  // optimize has no holes or legs in its result
  const json f = json::parse(slurp(s.dir + "/out/fill/fill_gaps.json"));
  EXPECT_NEAR(std::stod(rows[2][2]), f["coverage"].get<double>(), 1e-6);
  EXPECT_GE(std::stod(rows[2][2]), 0.6);
  EXPECT_EQ(rows[3][1], "error");
  EXPECT_NE(rows[3][8].find("\"zmax\" is not an option of vantage audit"), std::string::npos) << rows[3][8];
}
