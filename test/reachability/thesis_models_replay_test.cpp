// Replays the G-code of every thesis model, sliced with the nozzle-only cone, on the independent checker: no collision, top shells on the surface.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "reachability/sliced_part.hpp"
#include "support/mesh_models.hpp"

namespace nps::check {
namespace {

struct ThesisModel {
  std::string name;
  TriangleMesh mesh;
};

// The models of nps_make_models (the 1,000,000-facet quarter sphere left out: it is for bench/).
std::vector<ThesisModel> thesis_models() {
  std::vector<ThesisModel> models = {{"quarter sphere", models::make_quarter_sphere(40.0, 3800)},
                                     {"5 degree tilted box", models::make_tilted_box(40.0, 10.0, 5.0)},
                                     {"sphere cap block", models::make_sphere_cap_block(220.0, 50.0, 5.0, 50)},
                                     {"sin-cos waves", models::make_sincos_waves(40.0, 4.0, 10.0, 40.0, 80)}};
  for (int angle : {5, 10, 15, 20, 25, 30, 40})
    models.push_back({std::to_string(angle) + " degree ramp", models::make_ramp(angle, 40.0, 20.0, 2.0)});
  return models;
}

// With the shipped nozzle-only profile (45 degrees up to 7.5 mm) and its default collision model.
TEST(ThesisModelsReplay, NozzleOnlyConeMeetsNoPrintedMaterialAndTopShellsFollowTheModelTop) {
  const PrintConfig config = shipped_profile("ultimaker2_nozzle_only");
  for (const ThesisModel& m : thesis_models()) {
    SCOPED_TRACE(m.name);
    const SlicedPart part = slice_and_judge(m.mesh, config, false);
    const Judgement& j = part.judgement;
    std::cout << "[ measured ] " << m.name << ": " << j.collisions.size() << " collisions, kept "
              << j.kept_on_candidates_mm2 << " mm2, top shell path error mean " << j.path_top.mean_mm << " max "
              << j.path_top.max_mm << " mm, height field error on kept area mean " << j.kept_top.mean_mm
              << " mm, on upward area " << j.upward_top.mean_mm << " mm\n";
    EXPECT_TRUE(j.collisions.empty()) << j.collisions.size()
                                      << " collisions, first: " << j.collisions.front().describe()
                                      << part.slicer_report;
    if (j.path_top.cells > 0) {
      EXPECT_LE(j.path_top.mean_mm, 0.01) << "mean distance of the top shell's nozzle path from the model top";
      EXPECT_LE(j.path_top.max_mm, 0.05) << "largest distance of the top shell's nozzle path from the model top";
      // The height field's error is the path's plus the flat bead on the slope (width / 4 * tan).
      EXPECT_LE(j.kept_top.mean_mm, 0.03) << "printed top against the model top on the kept area";
    }
  }
}

}  // namespace
}  // namespace nps::check
