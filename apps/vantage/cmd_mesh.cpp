// `vantage mesh <generator>`: deterministic procedural meshes written as OBJ. Each generator is a
// sub-subcommand with its own options struct; a future `mesh extrude` registers beside them.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "options.hpp"
#include "vantage/core/error.hpp"
#include "vantage/geometry/procedural.hpp"
#include "vantage/io/obj_writer.hpp"

namespace vantage::cli {
namespace {

/// What every generator shares besides its parameter struct.
struct MeshOutputOptions {
  std::vector<double> size_m;  ///< X or X,Y; empty keeps the generator's default
  MeshOutput file;
};

template <class Params>
struct MeshOptions {
  Params params;
  MeshOutputOptions output;
};

template <class Params>
void apply_size(const MeshOutputOptions& o, Params& p) {
  if (o.size_m.empty()) return;
  p.size_x_m = o.size_m[0];
  p.size_y_m = o.size_m.size() > 1 ? o.size_m[1] : o.size_m[0];
}

/// The command line that reproduces a mesh, written into the OBJ header.
template <class Params>
std::string reproducing_command(const char* generator, const Params& p, const std::string& extra) {
  std::ostringstream s;
  s.precision(17);  // round-trips any double, so the header really reproduces the mesh
  s << "vantage mesh " << generator << " --seed " << p.seed << " --size " << p.size_x_m << ',' << p.size_y_m << " --triangles "
    << p.triangles << extra;
  return s.str();
}

void write_and_report(const char* generator, const std::string& command, const geometry::TriangleMesh& mesh,
                      const MeshOutputOptions& o) {
  const Aabb3 box = mesh.bounds();
  io::write_obj(o.file.out, mesh,
                command + "\n" + std::to_string(mesh.triangle_count()) + " triangles, " + std::to_string(mesh.vertices.size()) +
                    " vertices; local ENU metres, z up");
  fmt::print("{}: {} triangles, {} vertices\n", generator, mesh.triangle_count(), mesh.vertices.size());
  fmt::print("bounds: x [{:.3f}, {:.3f}]  y [{:.3f}, {:.3f}]  z [{:.3f}, {:.3f}] m\n", box.min.x(), box.max.x(), box.min.y(),
             box.max.y(), box.min.z(), box.max.z());
  fmt::print("wrote {}\n", o.file.out);
}

template <class Params>
void add_common_options(CLI::App& sub, MeshOptions<Params>& o) {
  const Params defaults;
  std::ostringstream size_help;
  size_help << "Area in metres, X or X,Y (square when one value); default " << defaults.size_x_m << ',' << defaults.size_y_m;
  sub.add_option("--seed", o.params.seed, "Random seed: the same seed and options give the same mesh, bit for bit")->required();
  sub.add_option("--size", o.output.size_m, size_help.str())->delimiter(',')->expected(1, 2)->type_name("X[,Y]");
  sub.add_option("--triangles", o.params.triangles,
                 "Target triangle count, " + std::to_string(geometry::kMinProceduralTriangles) + " … " +
                     std::to_string(geometry::kMaxProceduralTriangles) + " (the result is within ~1 %)")
      ->capture_default_str();
  add_mesh_output_options(&sub, o.output.file);
}

void setup_city(CLI::App& mesh) {
  auto o = std::make_shared<MeshOptions<geometry::CityParams>>();
  auto* sub = mesh.add_subcommand(
      "city", "Blocks of flat- and gable-roofed buildings with a few towers, separated by streets, on a ground plane");
  add_common_options(*sub, *o);
  sub->callback([o] {
    o->output.file.check();
    apply_size(o->output, o->params);
    const auto m = geometry::make_city(o->params);
    write_and_report("city", reproducing_command("city", o->params, ""), m, o->output);
  });
}

void setup_mountains(CLI::App& mesh) {
  auto o = std::make_shared<MeshOptions<geometry::MountainParams>>();
  auto* sub = mesh.add_subcommand("mountains", "Fractal terrain (ridged multifractal) as a heightfield grid");
  add_common_options(*sub, *o);
  sub->add_option("--relief", o->params.relief_m, "Height difference lowest to highest point (m)")->capture_default_str();
  sub->callback([o] {
    o->output.file.check();
    apply_size(o->output, o->params);
    const auto m = geometry::make_mountains(o->params);
    std::ostringstream extra;
    extra.precision(17);
    extra << " --relief " << o->params.relief_m;
    write_and_report("mountains", reproducing_command("mountains", o->params, extra.str()), m, o->output);
  });
}

void setup_plane(CLI::App& mesh) {
  auto o = std::make_shared<MeshOptions<geometry::PlaneParams>>();
  auto* sub = mesh.add_subcommand("plane", "Flat plane z = 0, tessellated into near-square cells");
  add_common_options(*sub, *o);
  sub->callback([o] {
    o->output.file.check();
    apply_size(o->output, o->params);
    const auto m = geometry::make_plane(o->params);
    write_and_report("plane", reproducing_command("plane", o->params, ""), m, o->output);
  });
}

}  // namespace

void setup_mesh(CLI::App& app) {
  auto* mesh = app.add_subcommand("mesh", "Generate deterministic procedural meshes (OBJ) for tests and demos");
  mesh->require_subcommand(1);
  setup_city(*mesh);
  setup_mountains(*mesh);
  setup_plane(*mesh);
  setup_mesh_extrude(*mesh);
}

}  // namespace vantage::cli
