// Writes the thesis test models as binary STL files: nps_make_models OUT_DIR.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "nonplanar_slicer/io/mesh_reader.hpp"
#include "support/mesh_models.hpp"

namespace {

void write_model(const std::filesystem::path& folder, const std::string& name, const nps::TriangleMesh& mesh) {
  const std::string path = (folder / name).string();
  nps::write_stl(mesh, path);
  std::printf("%s: %zu facets\n", path.c_str(), mesh.facet_count());
}

}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kUsage = "usage: nps_make_models OUT_DIR\nwrites the thesis test models there as binary STL\n";
  if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  // An option where the folder belongs is a mistake, not a folder to create.
  if (argc != 2 || argv[1][0] == '-') {
    std::fputs(kUsage, stderr);
    return 2;
  }
  try {
    const std::filesystem::path folder(argv[1]);
    std::filesystem::create_directories(folder);
    using namespace nps::models;
    write_model(folder, "quarter_sphere.stl", make_quarter_sphere(40.0, 3800));
    write_model(folder, "quarter_sphere_1m.stl", make_quarter_sphere(40.0, 1000000));
    write_model(folder, "tilted_box_5deg.stl", make_tilted_box(40.0, 10.0, 5.0));
    write_model(folder, "sphere_cap_block.stl", make_sphere_cap_block(220.0, 50.0, 5.0, 50));
    write_model(folder, "sincos_waves.stl", make_sincos_waves(40.0, 4.0, 10.0, 40.0, 80));
    for (int angle : {5, 10, 15, 20, 25, 30, 40}) {
      char name[32];
      std::snprintf(name, sizeof name, "ramp_%02d.stl", angle);
      write_model(folder, name, make_ramp(angle, 40.0, 20.0, 2.0));
    }
    // The parts of the surface-finish tests (issue 15): Z contouring, flow and the nozzle's lift.
    write_model(folder, "finish_ramp_30.stl", make_ramp(30.0, 12.0, 12.0, 1.0));
    write_model(folder, "finish_cone_30.stl", make_cone_block(16.0, 7.0, 30.0));
    write_model(folder, "finish_dome_25.stl", make_sphere_cap_block(24.0, 14.4, 1.0, 36));
    write_model(folder, "finish_ramp_with_post.stl",
                make_shells({{make_ramp(6.0, 30.0, 20.0, 1.0), nps::Vec3::Zero()},
                             {make_box(nps::Vec3(5.0, 5.0, 10.0)), nps::Vec3(12.0, 7.5, 0.0)}},
                            "ramp with post"));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "nps_make_models: %s\n", error.what());
    return 1;
  }
  return 0;
}
