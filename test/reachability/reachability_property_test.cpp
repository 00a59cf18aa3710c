// Property tests of issue 11 on >= 50 generated parts, the sin-cos waves and the hand-made cases: no collision, kept >= 95 % of reachable, top on the surface.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "reachability/sliced_part.hpp"
#include "support/generated_parts.hpp"

namespace nps::check {
namespace {

// NPS_REACHABILITY_PARTS=N judges N generated parts (default 50) besides the hand-made cases.
std::vector<models::GeneratedPart> parts() {
  const char* count = std::getenv("NPS_REACHABILITY_PARTS");
  std::vector<models::GeneratedPart> all = models::make_hand_made_cases();
  for (auto& p : models::make_generated_parts(count ? std::atoi(count) : 50)) all.push_back(std::move(p));
  return all;
}

struct SlicedRun {
  std::vector<models::GeneratedPart> parts;
  std::vector<SlicedPart> sliced;
  std::vector<std::string> errors;  // what the slicer threw, per part
};

// Slices and judges every part with 'config' (in parallel), once per process and label.
const SlicedRun& run(const std::string& label, const PrintConfig& config, bool with_reachability) {
  static std::map<std::string, SlicedRun> runs;
  auto found = runs.find(label);
  if (found != runs.end()) return found->second;
  SlicedRun& r = runs[label];
  r.parts = parts();
  r.sliced.resize(r.parts.size());
  r.errors.resize(r.parts.size());
  tbb::parallel_for(std::size_t(0), r.parts.size(), [&](std::size_t i) {
    try {
      r.sliced[i] = slice_and_judge(r.parts[i].mesh, config, with_reachability);
    } catch (const std::exception& e) {
      r.errors[i] = e.what();
    }
  });
  for (std::size_t i = 0; i < r.parts.size(); ++i) {
    const Judgement& j = r.sliced[i].judgement;
    std::ostringstream line;
    line << std::fixed << std::setprecision(1) << "[ measured ] " << label << " | " << r.parts[i].name
         << " | collisions " << j.collisions.size() << " | reachable " << j.reachable_mm2 << " mm2 | kept "
         << j.kept_reachable_mm2 << " mm2 | ratio " << std::setprecision(3)
         << (j.reachable_mm2 > 0 ? j.kept_reachable_mm2 / j.reachable_mm2 : 1.0) << std::setprecision(1)
         << " | kept unreachable " << j.kept_unreachable_mm2 << " mm2 | path error mean " << std::setprecision(4)
         << j.path_top.mean_mm << " mm | height field error on kept " << j.kept_top.mean_mm << " mm"
         << (r.errors[i].empty() ? "" : " | slicer error: " + r.errors[i]) << "\n";
    std::cout << line.str();
  }
  return r;
}

const SlicedRun& nozzle_only_run() {
  return run("nozzle-only cone", shipped_profile("ultimaker2_nozzle_only", {{"collision_model", "cone"}}), true);
}
const SlicedRun& default_run() { return run("default head", shipped_profile("generic_marlin"), false); }

std::string part_text(const SlicedRun& r, std::size_t i) {
  return r.parts[i].name + " (" + r.parts[i].description + ")";
}

void expect_no_collisions(const SlicedRun& r) {
  for (std::size_t i = 0; i < r.parts.size(); ++i) {
    ASSERT_TRUE(r.errors[i].empty()) << part_text(r, i) << ": slicer failed: " << r.errors[i];
    const Judgement& j = r.sliced[i].judgement;
    EXPECT_EQ(j.collisions.size(), 0u) << part_text(r, i)
                                       << ": expected no move whose cone meets material printed before it, found "
                                       << j.collisions.size() << "; deepest: " <<
        [&] {
          const Collision* worst = &j.collisions.front();
          for (const Collision& c : j.collisions)
            if (c.penetration_mm > worst->penetration_mm) worst = &c;
          return worst->describe();
        }() << r.sliced[i].slicer_report;
  }
}

TEST(ReachabilityNozzleOnlyCone, NoMoveMeetsTheMaterialPrintedBeforeIt) { expect_no_collisions(nozzle_only_run()); }

TEST(ReachabilityDefaultHead, NoMoveMeetsTheMaterialPrintedBeforeIt) { expect_no_collisions(default_run()); }

TEST(ReachabilityNozzleOnlyCone, KeepsAtLeast95PercentOfTheReachableAreaNonplanar) {
  const SlicedRun& r = nozzle_only_run();
  for (std::size_t i = 0; i < r.parts.size(); ++i) {
    ASSERT_TRUE(r.errors[i].empty()) << part_text(r, i) << ": slicer failed: " << r.errors[i];
    const Judgement& j = r.sliced[i].judgement;
    if (j.kept_reachable_mm2 >= 0.95 * j.reachable_mm2) continue;
    std::ostringstream surfaces;
    for (const SurfaceResult& s : j.surfaces)
      surfaces << "\n    candidate " << s.surface.area_mm2 << " mm2, z " << s.surface.z_min << ".." << s.surface.z_max
               << ": reachable " << s.reachable_mm2 << ", kept " << s.kept_reachable_mm2 << " of it mm2";
    ADD_FAILURE() << part_text(r, i) << ": expected kept nonplanar area >= 95 % of the reachable " << j.reachable_mm2
                  << " mm2 (" << 0.95 * j.reachable_mm2 << " mm2), found " << j.kept_reachable_mm2 << " mm2 of it kept"
                  << surfaces.str() << r.sliced[i].slicer_report;
  }
}

TEST(ReachabilityNozzleOnlyCone, TopShellsFollowTheModelTopWithinTenMicronsOnAverage) {
  const SlicedRun& r = nozzle_only_run();
  for (std::size_t i = 0; i < r.parts.size(); ++i) {
    ASSERT_TRUE(r.errors[i].empty()) << part_text(r, i) << ": slicer failed: " << r.errors[i];
    const Judgement& j = r.sliced[i].judgement;
    if (j.path_top.cells == 0) continue;  // nothing kept: the area test reports it
    EXPECT_LE(j.path_top.mean_mm, 0.01) << part_text(r, i)
                                        << ": expected the top shell's nozzle path within 0.01 mm of the model top "
                                        << "on average, found " << j.path_top.mean_mm << " mm (max "
                                        << j.path_top.max_mm << " mm, " << j.path_top.cells << " samples)";
  }
}

}  // namespace
}  // namespace nps::check
