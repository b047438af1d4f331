// The catalogue of hostile and careless input: one row per case (input files written here,
// the command, the exit code, a pattern the one-line error must match), each run through the
// real binary. Every row also checks that the run left nothing: no --out, no staging folder, no
// lock, no temporary.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/scenes.hpp"

namespace fs = std::filesystem;
using vantage::testing::run_cli;

namespace {

struct Row {
  const char* name;
  std::vector<std::pair<std::string, std::string>> files;  // name, content (written in the scratch dir)
  std::string args;                                        // {d} = the scratch dir
  int exit_code;
  std::string pattern;  // ECMAScript regex searched in stderr
};

const std::string kPlane = "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nf 1 2 3\nf 1 3 4\n";
const std::string kWaypoints = "x,y,z\n50,50,40\n";
std::string ply(const std::string& format, long vertices, const std::string& body) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
         "end_header\n" +
         body;
}
std::string square_area(const std::string& holes) {
  return R"({"type":"Polygon","coordinates":[[[0,0],[100,0],[100,100],[0,100],[0,0]])" + holes + "]}";
}
std::string asc(double x0, double y0, double cell, int n, int m = 0) {
  std::string s = "ncols " + std::to_string(n) + "\nnrows " + std::to_string(m ? m : n) + "\nxllcorner " + std::to_string(x0) +
                  "\nyllcorner " + std::to_string(y0) + "\ncellsize " + std::to_string(cell) + "\n";
  if (m == 0)
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) s += "10 ";
      s += "\n";
    }
  return s;
}
const std::string kWgs84Prj =
    R"(GEOGCS["WGS 84",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137,298.257223563]],PRIMEM["Greenwich",0],UNIT["Degree",0.017453292519943295]])";
std::string le32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

// Common argument tails.
const std::string kSite = "--mesh {d}/plane.obj --waypoints {d}/wp.csv --out {d}/out";
const std::pair<std::string, std::string> kPlaneFile{"plane.obj", kPlane}, kWpFile{"wp.csv", kWaypoints};

std::vector<Row> rows() {
  return {
      // ---- options (exit 1) ----
      {"out_missing", {kPlaneFile, kWpFile}, "audit --mesh {d}/plane.obj --waypoints {d}/wp.csv", 1, "--out is required"},
      {"out_empty", {kPlaneFile, kWpFile}, "audit --mesh {d}/plane.obj --waypoints {d}/wp.csv --out ''", 1, "--out must not be empty"},
      {"out_is_file", {kPlaneFile, kWpFile, {"outfile", "x"}}, "audit --mesh {d}/plane.obj --waypoints {d}/wp.csv --out {d}/outfile", 1,
       "exists and is not a directory"},
      {"threads_negative", {kPlaneFile, kWpFile}, "audit " + kSite + " --threads -1", 1, "--threads must be"},
      {"max_memory_word", {kPlaneFile, kWpFile}, "audit " + kSite + " --max-memory lots", 1, "--max-memory must be a size"},
      {"max_memory_tiny", {kPlaneFile, kWpFile}, "audit " + kSite + " --max-memory 100K", 1, "--max-memory must be at least 1M"},
      {"max_memory_negative", {kPlaneFile, kWpFile}, "audit " + kSite + " --max-memory -4G", 1, "--max-memory must be a size"},
      {"max_seconds_negative", {kPlaneFile, kWpFile}, "audit " + kSite + " --max-seconds -1", 1, "--max-seconds must be"},
      {"max_seconds_nan", {kPlaneFile, kWpFile}, "audit " + kSite + " --max-seconds nan", 1, "--max-seconds"},
      {"optimize_seed_negative", {kPlaneFile, kWpFile}, "optimize " + kSite + " --seed -1", 1, "--seed"},
      {"plan_seed_negative", {kPlaneFile}, "plan waypoints --mesh {d}/plane.obj --out {d}/out --seed -1", 1, "--seed"},
      {"scale_zero", {kPlaneFile, kWpFile}, "audit " + kSite + " --scale 0", 1, "--scale must be a positive number"},
      {"scale_nan", {kPlaneFile, kWpFile}, "audit " + kSite + " --scale nan", 1, "--scale"},
      {"fov_word", {kPlaneFile, kWpFile}, "audit " + kSite + " --camera-fov wide", 1, "camera-fov"},
      {"resolution_negative", {kPlaneFile, kWpFile}, "audit " + kSite + " --resolution -1", 1, "--resolution"},
      {"resolution_tiny", {kPlaneFile, kWpFile}, "audit " + kSite + " --resolution 1e-6", 1, "--resolution 1e-06 m gives 1e\\+16 cells"},
      {"along_track_zero", {kPlaneFile, kWpFile}, "audit " + kSite + " --along-track 0", 1, "--along-track"},
      {"along_track_negative", {kPlaneFile, kWpFile}, "audit " + kSite + " --along-track -5", 1, "--along-track"},
      {"unknown_option", {kPlaneFile, kWpFile}, "audit " + kSite + " --camera-fow 30", 1, "camera-fow"},
      {"up_axis", {kPlaneFile, kWpFile}, "audit " + kSite + " --up x", 1, "--up"},
      {"hillshade_value", {kPlaneFile, kWpFile}, "audit " + kSite + " --hillshade maybe", 1, "--hillshade"},
      {"kml_relative_value", {kPlaneFile, kWpFile}, "audit " + kSite + " --kml-relative sea", 1, "--kml-relative"},
      {"no_subcommand", {}, "--out {d}/out", 1, "subcommand"},
      // ---- mission files ----
      {"mission_misspelt_key",
       {kPlaneFile, kWpFile, {"m.toml", "[audit]\nmesh = \"plane.obj\"\n\n# the field of view\ncamera-fow = 30\n"}},
       "--config {d}/m.toml audit " + kSite, 1, "m\\.toml:5: unknown key 'camera-fow': 'audit' has no --camera-fow option"},
      {"mission_bad_section", {kPlaneFile, kWpFile, {"m.toml", "[audti]\nout = \"x\"\n"}}, "--config {d}/m.toml audit " + kSite, 1,
       "m\\.toml:1: \\[audti\\] is not a subcommand"},
      {"mission_garbage_line", {kPlaneFile, kWpFile, {"m.toml", "[audit]\nthis is not toml\n"}}, "--config {d}/m.toml audit " + kSite,
       1, "m\\.toml:2: expected key = value"},
      {"mission_unclosed_section", {kPlaneFile, kWpFile, {"m.toml", "[audit\n"}}, "--config {d}/m.toml audit " + kSite, 1,
       "m\\.toml:1: section header needs a closing"},
      {"mission_missing", {kPlaneFile, kWpFile}, "--config {d}/none.toml audit " + kSite, 2, "none\\.toml: cannot open the mission file"},
      {"mission_sub_subcommand_key", {kPlaneFile, {"m.toml", "[plan.waypoints]\naltitud = 50\n"}},
       "--config {d}/m.toml plan waypoints --mesh {d}/plane.obj --out {d}/out", 1, "m\\.toml:2: unknown key 'altitud'"},
      // ---- meshes (exit 2) ----
      {"mesh_missing", {kWpFile}, "audit " + kSite, 2, "plane\\.obj: no such file"},
      {"mesh_directory", {kWpFile, {"plane.obj/x", "x"}}, "audit " + kSite, 2, "plane\\.obj: is a directory"},
      {"mesh_empty", {kWpFile, {"plane.obj", ""}}, "audit " + kSite, 2, "plane\\.obj: file is empty"},
      // Game-asset formats are read again since issue 33 (the import child contains their
      // crashes and runaways): each malformed one is one line naming the file.
      {"mesh_md5", {kWpFile, {"a.md5mesh", "MD5Version 10\nnumJoints 2147483647\n"}}, "audit --mesh {d}/a.md5mesh --waypoints {d}/wp.csv --out {d}/out", 2,
       "a\\.md5mesh: "},
      {"mesh_mdc", {kWpFile, {"a.mdc", "IDPC" + le32(2) + std::string(64, 'A') + le32(0xffffffffu)}},
       "audit --mesh {d}/a.mdc --waypoints {d}/wp.csv --out {d}/out", 2, "a\\.mdc: "},
      {"mesh_csm", {kWpFile, {"a.csm", "$Filename x\n$Lastframe 99999999\n$Order\nA\n"}}, "audit --mesh {d}/a.csm --waypoints {d}/wp.csv --out {d}/out", 2,
       "a\\.csm: "},
      {"mesh_ndo", {kWpFile, {"a.ndo", std::string("nendo 1.1\0", 10) + le32(0xffffff00u)}},
       "audit --mesh {d}/a.ndo --waypoints {d}/wp.csv --out {d}/out", 2, "a\\.ndo: "},
      {"mesh_x", {kWpFile, {"a.x", "xof 0302txt 0032\nMesh { 4294967295; }\n"}}, "audit --mesh {d}/a.x --waypoints {d}/wp.csv --out {d}/out", 2,
       "a\\.x: "},
      {"mesh_pk3", {kWpFile, {"a.pk3", std::string("PK\x03\x04", 4) + std::string(26, '\xff')}},
       "audit --mesh {d}/a.pk3 --waypoints {d}/wp.csv --out {d}/out", 2, "a\\.pk3: "},
      {"mesh_iqm", {kWpFile, {"a.iqm", std::string("INTERQUAKEMODEL\0", 16) + le32(2) + std::string(100, '\xff')}},
       "audit --mesh {d}/a.iqm --waypoints {d}/wp.csv --out {d}/out", 2, "a\\.iqm: "},
      {"mesh_no_extension", {kWpFile, {"mesh", "hello\n"}}, "audit --mesh {d}/mesh --waypoints {d}/wp.csv --out {d}/out", 2,
       "format not supported \\(no extension\\)"},
      {"mesh_md5_as_ply", {kWpFile, {"a.ply", "MD5Version 10\nnumJoints 2147483647\n"}},
       "audit --mesh {d}/a.ply --waypoints {d}/wp.csv --out {d}/out", 2, "a\\.ply: "},
      {"ply_nan", {kWpFile, {"a.ply", ply("ascii", 3, "0 0 0\n1 0 0\nnan 1 0\n3 0 1 2\n")}},
       "audit --mesh {d}/a.ply --waypoints {d}/wp.csv --out {d}/out", 2, "a\\.ply:12: PLY value is not a number"},
      {"ply_declared_billion", {kWpFile, {"a.ply", ply("binary_little_endian", 1000000000, std::string(40, '\0'))}},
       "audit --mesh {d}/a.ply --waypoints {d}/wp.csv --out {d}/out", 2, "declares 1000000000 'vertex' elements"},
      {"ply_face_out_of_range", {kWpFile, {"a.ply", ply("ascii", 3, "0 0 0\n1 0 0\n0 1 0\n3 0 1 70000\n")}},
       "audit --mesh {d}/a.ply --waypoints {d}/wp.csv --out {d}/out", 2, "a\\.ply: "},
      {"off_runaway", {kWpFile, {"a.off", "OFF\n3 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n"}},
       "audit --mesh {d}/a.off --waypoints {d}/wp.csv --out {d}/out --max-memory 300M", 2,
       "a\\.off:2: OFF declares 3 vertices and 1000000000 faces"},
      {"obj_nan", {kWpFile, {"plane.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n"}}, "audit " + kSite, 2,
       "plane\\.obj:3: vertex coordinate is NaN or infinite"},
      {"obj_inf", {kWpFile, {"plane.obj", "v 0 0 0\nv 1 0 0\nv 1e999 1 0\nf 1 2 3\n"}}, "audit " + kSite, 2, "plane\\.obj:3: "},
      {"obj_bad_index", {kWpFile, {"plane.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n"}}, "audit " + kSite, 2, "plane\\.obj:3: face refers to vertex 9"},
      {"obj_no_triangles", {kWpFile, {"plane.obj", "v 0 0 0\nv 1 1 1\n"}}, "audit " + kSite, 2, "plane\\.obj: mesh has no triangles"},
      {"obj_ecef", {kWpFile, {"plane.obj", "v 3924000 301000 5002000\nv 3924100 301000 5002000\nv 3924000 301100 5002000\nf 1 2 3\n"}},
       "audit " + kSite, 2, "Earth-centred"},
      {"obj_scale_overflow", {kWpFile, {"plane.obj", "v 0 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n"}}, "audit " + kSite + " --scale 1e10", 2,
       "infinite after --scale"},
      {"obj_control_bytes_in_name", {kWpFile}, std::string("audit --mesh '{d}/a\x01\x02.md5' --waypoints {d}/wp.csv --out {d}/out"), 2,
       "a\\?\\?\\.md5"},
      // ---- plans and waypoints ----
      {"waypoints_missing", {kPlaneFile}, "audit " + kSite, 2, "wp\\.csv"},
      {"waypoints_directory", {kPlaneFile, {"wp.csv/x", "x"}}, "audit " + kSite, 2, "wp\\.csv"},
      {"plan_garbage", {kPlaneFile, {"p.plan", "{\"fileType\": 7"}}, "audit --mesh {d}/plane.obj --plan {d}/p.plan --out {d}/out", 2, "p\\.plan"},
      // make fuzz (fuzz_qgc): the reader lets nlohmann's out_of_range through; the CLI still gives one line.
      {"plan_number_overflow", {kPlaneFile, {"p.plan", R"({"fileType": "Plan", "version": 1, "mission": {"items": [], "cruiseSpeed": 7e9012}})"}},
       "audit --mesh {d}/plane.obj --plan {d}/p.plan --out {d}/out", 2, "number overflow parsing '7e9012'"},
      // ---- areas and obstacles ----
      {"area_hole_crosses_shell", {kPlaneFile, kWpFile, {"a.geojson", square_area(R"(,[[80,20],[120,20],[120,40],[80,40],[80,20]])")}},
       "audit " + kSite + " --area {d}/a.geojson --area-crs local", 2, "a\\.geojson: .*crosses"},
      {"area_hole_outside", {kPlaneFile, kWpFile, {"a.geojson", square_area(R"(,[[120,20],[140,20],[140,40],[120,40],[120,20]])")}},
       "audit " + kSite + " --area {d}/a.geojson --area-crs local", 2, "hole 1 lies outside the outer ring"},
      {"area_bow_tie", {kPlaneFile, kWpFile, {"a.geojson", R"({"type":"Polygon","coordinates":[[[0,0],[100,100],[100,0],[0,100],[0,0]]]})"}},
       "audit " + kSite + " --area {d}/a.geojson --area-crs local", 2, "intersects itself"},
      {"area_infinite", {kPlaneFile, kWpFile, {"a.geojson", R"({"type":"Polygon","coordinates":[[[0,0],[1e999,0],[100,100],[0,0]]]})"}},
       "audit " + kSite + " --area {d}/a.geojson --area-crs local", 2, "a\\.geojson: malformed JSON: number overflow"},
      {"area_not_json", {kPlaneFile, kWpFile, {"a.geojson", "{{{{"}}, "audit " + kSite + " --area {d}/a.geojson", 2, "a\\.geojson"},
      {"obstacles_not_json", {kWpFile, {"o.geojson", "\x01\x02garbage"}}, "audit --obstacles {d}/o.geojson --waypoints {d}/wp.csv --out {d}/out", 2,
       "o\\.geojson"},
      {"obstacles_no_height",
       {kWpFile, {"o.geojson", R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":)" +
                                   square_area("") + "}]}"}},
       "audit --obstacles {d}/o.geojson --waypoints {d}/wp.csv --out {d}/out", 2, "o\\.geojson"},
      // ---- DEMs ----
      {"dem_missing", {kWpFile}, "audit --dem {d}/d.tif --waypoints {d}/wp.csv --out {d}/out", 2, "d\\.tif: no such file"},
      {"dem_not_raster", {kWpFile, {"d.tif", "hello"}}, "audit --dem {d}/d.tif --waypoints {d}/wp.csv --out {d}/out", 2, "d\\.tif: GDAL cannot read"},
      {"dem_degrees_no_crs", {kWpFile, {"d.asc", asc(4.35, 52.0, 0.0003, 8)}}, "audit --dem {d}/d.asc --waypoints {d}/wp.csv --out {d}/out", 2,
       "d\\.asc: raster has no CRS .* looks like degrees"},
      {"dem_whole_globe", {kWpFile, {"d.asc", asc(-180.0, -60.0, 30.0, 4)}, {"d.prj", kWgs84Prj}},
       "audit --dem {d}/d.asc --waypoints {d}/wp.csv --out {d}/out", 2, "spans 120\\.0° of longitude, more than one UTM zone"},
      {"dem_polar", {kWpFile, {"d.asc", asc(10.0, 88.0, 0.25, 8)}, {"d.prj", kWgs84Prj}},
       "audit --dem {d}/d.asc --waypoints {d}/wp.csv --out {d}/out", 2, "beyond UTM \\(84° N to 80° S\\)"},
      {"dem_huge_declared", {kWpFile, {"d.asc", asc(0.0, 0.0, 1.0, 100000, 100000) + "1 2 3\n"}},
       "audit --dem {d}/d.asc --waypoints {d}/wp.csv --out {d}/out --max-memory 500M", 2,
       "d\\.asc: its 100000 x 100000 cells needs 149 GB of memory.*; --max-memory is 500 MB"},
      // ---- budgets ----
      {"along_track_billion", {kPlaneFile, {"wp.csv", "x,y,z\n0,0,40\n100,0,40\n"}}, "audit " + kSite + " --along-track 1e-7 --max-memory 500M", 2,
       "--along-track 1e-07 m: 1e\\+09 camera positions needs"},
      {"resolution_fine_over_budget", {kPlaneFile, kWpFile}, "audit " + kSite + " --resolution 0.02 --max-memory 200M --samples-csv", 2,
       "the 5000 x 5000 sample raster at --resolution 0\\.02 m needs"},
  };
}

// gtest prints the row's name, not its bytes.
void PrintTo(const Row& row, std::ostream* os) { *os << row.name; }

class Catalogue : public ::testing::TestWithParam<Row> {};

TEST_P(Catalogue, OneLineExitCodeAndNothingWritten) {
  const Row& row = GetParam();
  const std::string d = vantage::testing::temp_dir(std::string("catalogue_") + row.name);
  for (const auto& [name, content] : row.files) {
    const fs::path p = fs::path(d) / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << content;
  }
  std::string args = row.args;
  for (std::size_t at; (at = args.find("{d}")) != std::string::npos;) args.replace(at, 3, d);
  const auto before = std::distance(fs::directory_iterator(d), fs::directory_iterator());
  const auto r = run_cli(args, d);
  EXPECT_EQ(r.exit_code, row.exit_code) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(row.pattern))) << "stderr: " << r.err << "pattern: " << row.pattern;
  // One line: "vantage: error: …\n" and nothing else (no library warnings before it).
  EXPECT_EQ(r.err.rfind("vantage: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(fs::path(d) / "out"));
  // Inputs, .stdout and .stderr: no staging folder, lock or temporary left beside them.
  const auto after = std::distance(fs::directory_iterator(d), fs::directory_iterator());
  EXPECT_EQ(after, before + 2) << "left files in " << d;
}

INSTANTIATE_TEST_SUITE_P(Hostile, Catalogue, ::testing::ValuesIn(rows()),
                         [](const ::testing::TestParamInfo<Row>& p) { return std::string(p.param.name); });

TEST(CatalogueSize, AtLeastSixtyRows) { EXPECT_GE(rows().size(), 60u); }

}  // namespace
