// Tests of sequential printing: each part finished before the next, travels kept above the parts
// printed, and a job whose gantry would hit a printed part refused (URDF printer e3d_slim).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "checker/print_order.hpp"
#include "nonplanar_slicer/collision/printer_model.hpp"
#include "nonplanar_slicer/pipeline/part_arrangement.hpp"
#include "support/input_error_expectation.hpp"
#include "support/mesh_models.hpp"
#include "support/overhang_models.hpp"
#include "support/temp_folder.hpp"

namespace nps {
namespace {

PrintConfig sequential_config() {
  PrintConfig config;
  config.nonplanar_layers = false;
  config.sequential_printing = true;
  config.start_gcode = "";
  config.printhead_urdf = "urdf/e3d_slim.urdf";
  return config;
}

JobPart box_at(const std::string& name, const Vec3& size, double x, double y) {
  JobPart part;
  part.name = name;
  part.mesh = models::make_box(size);
  part.placement.center_on_bed = false;
  part.placement.translation_mm = Vec3(x, y, 0.0);
  return part;
}

ParsedGcode print(std::vector<JobPart> parts, const PrintConfig& config) {
  const Slicer slicer(config_for_arranged_mesh(config));
  const testing::TempFolder folder;
  const std::string path = folder.file("sequential.gcode");
  slice_parts(std::move(parts), config, slicer, path);
  const check::PrintOrderReport order = check::check_print_order_of_file(path, config);
  EXPECT_TRUE(order.holds()) << "print order: " << order.summary();
  std::ifstream in(path);
  return read_gcode(in, path);
}

bool over(const Vec3& p, double x0, double y0, double side, double margin) {
  return p.x() > x0 - margin && p.x() < x0 + side + margin && p.y() > y0 - margin && p.y() < y0 + side + margin;
}

TEST(SequentialPrint, EachPartIsFinishedBeforeTheNextAndTravelsStayAboveIt) {
  // The low part first, the tall one far from it (its gantry rods run 28 mm towards +y).
  const ParsedGcode gcode = print({box_at("low", Vec3(10, 10, 8), 50, 50), box_at("tall", Vec3(10, 10, 12), 120, 120)},
                                  sequential_config());
  bool tall_started = false;
  double low_top = 0.0;
  int tall_layers = 0, last_layer = -1;
  for (const GcodeMove& m : gcode.moves) {
    if (m.layer < 0) continue;
    const bool on_low = over(m.to, 50, 50, 10, 0.5), on_tall = over(m.to, 120, 120, 10, 0.5);
    if (m.is_extrusion && m.type != "Skirt/Brim") {
      if (on_tall && !tall_started) {
        tall_started = true;
        EXPECT_NEAR(m.to.z(), 0.3, 1e-6) << "the tall part starts on the bed";
      }
      if (on_low) {
        EXPECT_FALSE(tall_started) << "the low part is printed on after the tall one started, at " << m.to.transpose();
        low_top = std::max(low_top, m.to.z());
      }
      if (on_tall && m.layer != last_layer) ++tall_layers;
      last_layer = m.layer;
    }
    // Once the low part is done, no move passes through it (sampled along each move).
    for (int i = 0; tall_started && i <= 50; ++i) {
      const Vec3 p = m.from + (m.to - m.from) * (i / 50.0);
      if (over(p, 50, 50, 10, 0.3)) EXPECT_GT(p.z(), low_top) << "through the low part at " << p.transpose();
    }
  }
  EXPECT_NEAR(low_top, 8.0, 1e-6);
  EXPECT_TRUE(tall_started);
  EXPECT_GE(tall_layers, 55) << "the tall part's 12 mm in layers after the low part's";
}

TEST(SequentialPrint, APartTheGantryWouldHitIsRefusedNamingTheLinkAndBothParts) {
  // The tall part first; the low one after it 28 mm towards -y and 60 mm away in x: the head
  // clears the tall part, but the X gantry rods, 20 mm above the tip, run through it.
  EXPECT_TRUE(testing::throws_input_error(
      [] { print({box_at("tall.stl", Vec3(10, 10, 30), 120, 78), box_at("low.stl", Vec3(10, 10, 5), 50, 50)},
                 sequential_config()); },
      {"sequential printing", "'low.stl'", "'tall.stl'", "x_gantry"}));
  // The other way round the gantry passes over the low part while the tall one grows.
  EXPECT_NO_THROW(print({box_at("low.stl", Vec3(10, 10, 5), 50, 50), box_at("tall.stl", Vec3(10, 10, 30), 120, 78)},
                        sequential_config()));
}

// Issue 22: PrusaSlicer's sphere and cone in one sequential job were arranged part_spacing_mm
// (6 mm) apart, as for a job printed together, and refused. A sphere taller than e3d_slim's
// gantry rods (16 mm above the tip) and a cylinder, both arranged: the rods rule out a row, so
// the cylinder goes behind the sphere (+y) with the fan duct's 22 mm of room, and the job prints.
TEST(SequentialPrint, ArrangedPartsGetTheRoomTheHeadNeedsAndPrint) {
  std::vector<JobPart> parts(2);
  parts[0].name = "sphere";
  parts[0].mesh = models::make_sphere(15.5, 24);
  parts[1].name = "cylinder";
  parts[1].mesh = models::make_cylinder(14.0, 0.0, 25.0, 48);
  const PrintConfig config = sequential_config();
  const ArrangedParts arranged = arrange_parts(parts, config, [&](double earlier) {
    return sequential_gaps(PrinterModel::from_urdf_file(printhead_urdf_path(config, NPS_SOURCE_DIR), NPS_SOURCE_DIR),
                           config, earlier);
  });
  const BoundingBox3& sphere = arranged.bounds[0];
  const BoundingBox3& cylinder = arranged.bounds[1];
  EXPECT_GE(cylinder.min.y() - sphere.max.y(), 22.0) << "the fan duct (radius 22 mm) needs that much room behind the sphere";
  EXPECT_LT(cylinder.min.x(), sphere.max.x()) << "a gantry rod 16 mm up rules out the row: the cylinder goes behind";
  const ParsedGcode gcode = print(std::move(parts), config);
  EXPECT_GT(gcode.moves.size(), 1000u);
}

}  // namespace
}  // namespace nps
