// Tests the URDF printer model: shipped printers load, links sit where the tip puts them, bad URDF is refused clearly.
#include "nonplanar_slicer/collision/printer_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <map>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/io/mesh_reader.hpp"

namespace nps {
namespace {

const std::string kSourceDir = NPS_SOURCE_DIR;
const Vec3 kTip(100.0, 50.0, 10.0);

PrinterModel load_printer(const std::string& name) {
  return PrinterModel::from_urdf_file(kSourceDir + "/urdf/" + name + ".urdf", kSourceDir);
}

Eigen::Isometry3d pose_of(const PrinterModel& printer, const std::string& link, const Vec3& tip) {
  const std::vector<Eigen::Isometry3d> poses = printer.link_poses(tip);
  for (std::size_t i = 0; i < printer.links().size(); ++i)
    if (printer.links()[i].name == link) return poses[i];
  ADD_FAILURE() << "printer '" << printer.name() << "' has no collision link '" << link << "'";
  return Eigen::Isometry3d::Identity();
}

const PrinterLink& link_named(const PrinterModel& printer, const std::string& name) {
  for (const PrinterLink& link : printer.links())
    if (link.name == name) return link;
  throw std::runtime_error("no link " + name);
}

// Axis-aligned bounds (bed frame, mm) of a box shape of 'link' with the tip at 'tip'.
BoundingBox3 box_bounds(const PrinterModel& printer, const std::string& link, const Vec3& tip) {
  const CollisionShape& box = link_named(printer, link).shapes.at(0);
  EXPECT_EQ(box.type, CollisionShape::Type::Box);
  const Eigen::Isometry3d pose = pose_of(printer, link, tip) * box.origin;
  BoundingBox3 bounds;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 sign((corner & 1) ? 0.5 : -0.5, (corner & 2) ? 0.5 : -0.5, (corner & 4) ? 0.5 : -0.5);
    bounds.extend(pose * sign.cwiseProduct(box.box_size_mm));
  }
  return bounds;
}

// A three-axis printer whose 'nozzle' link carries 'nozzle_collision' and whose tip frame is
// 'tip_frame'; 'extra' is pasted inside <robot>.
std::string small_printer_urdf(const std::string& nozzle_collision, const std::string& tip_frame = "nozzle_tip",
                               const std::string& extra = "") {
  const std::string limit = "<limit lower=\"0\" upper=\"0.2\" effort=\"1\" velocity=\"1\"/>";
  return "<robot name=\"small\"><link name=\"world\"/><link name=\"print_bed\"/>"
         "<link name=\"gantry\"/><link name=\"carriage\"/>"
         "<link name=\"nozzle\">" + nozzle_collision + "</link><link name=\"" + tip_frame + "\"/>"
         "<joint name=\"z\" type=\"prismatic\"><parent link=\"world\"/><child link=\"print_bed\"/>"
         "<axis xyz=\"0 0 -1\"/>" + limit + "</joint>"
         "<joint name=\"y\" type=\"prismatic\"><parent link=\"world\"/><child link=\"gantry\"/>"
         "<axis xyz=\"0 1 0\"/>" + limit + "</joint>"
         "<joint name=\"x\" type=\"prismatic\"><parent link=\"gantry\"/><child link=\"carriage\"/>"
         "<axis xyz=\"1 0 0\"/>" + limit + "</joint>"
         "<joint name=\"n\" type=\"fixed\"><parent link=\"carriage\"/><child link=\"nozzle\"/></joint>"
         "<joint name=\"t\" type=\"fixed\"><parent link=\"nozzle\"/><child link=\"" + tip_frame + "\"/></joint>" +
         extra + "</robot>";
}

std::string box_collision() {
  return "<collision><geometry><box size=\"0.01 0.01 0.01\"/></geometry></collision>";
}

std::string mesh_collision(const std::string& filename) {
  return "<collision><geometry><mesh filename=\"" + filename + "\"/></geometry></collision>";
}

PrinterModel from_string(const std::string& urdf) {
  return PrinterModel::from_urdf_string(urdf, "test printer", kSourceDir + "/urdf", kSourceDir);
}

// Expects 'load' to throw InputError whose message holds every one of 'parts'.
void expect_input_error(const std::function<void()>& load, std::initializer_list<std::string> parts) {
  try {
    load();
    ADD_FAILURE() << "expected an InputError naming the problem, but loading succeeded";
  } catch (const InputError& error) {
    const std::string message = error.what();
    for (const std::string& part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << "message \"" << message << "\" should mention '" << part << "'";
  }
}

TEST(PrinterModel, ShippedPrintersLoadWithTheirHeadLinks) {
  const PrinterModel um2 = load_printer("ultimaker2");
  EXPECT_EQ(um2.name(), "ultimaker2");
  for (const char* link : {"nozzle", "heater_block", "head", "fan_shroud", "x_carriage", "y_carriage"})
    EXPECT_FALSE(link_named(um2, link).shapes.empty()) << link;
  const PrinterModel e3d = load_printer("e3d_slim");
  EXPECT_EQ(e3d.name(), "e3d_slim");
  for (const char* link : {"nozzle", "heater_block", "heat_sink", "fan_duct", "x_carriage", "x_gantry"})
    EXPECT_FALSE(link_named(e3d, link).shapes.empty()) << link;
  for (const PrinterModel* printer : {&um2, &e3d})
    for (const PrinterLink& link : printer->links())
      for (const CollisionShape& shape : link.shapes)
        if (shape.type == CollisionShape::Type::Mesh)
          EXPECT_TRUE(std::filesystem::path(shape.mesh_path).is_absolute() &&
                      std::filesystem::exists(shape.mesh_path))
              << link.name << ": " << shape.mesh_path;
}

TEST(PrinterModel, ShippedHeadMeshesAreClosedAndInMetres) {
  for (const char* name : {"ultimaker2_nozzle.stl", "e3d_v6_nozzle.stl", "e3d_fan_duct_ring.stl"}) {
    MeshReport report;
    const TriangleMesh mesh = load_mesh(kSourceDir + "/urdf/meshes/" + name, &report);
    EXPECT_TRUE(report.watertight()) << name;
    EXPECT_GT(mesh.volume(), 0.0) << name << " should face outward";
    EXPECT_LT(mesh.bounds().size().maxCoeff(), 0.05) << name << " should be in metres (URDF units)";
  }
}

TEST(PrinterModel, NozzleLinkOriginIsAtTheTipOnEveryPrinter) {
  for (const char* name : {"ultimaker2", "e3d_slim"}) {
    const PrinterModel printer = load_printer(name);
    const Eigen::Isometry3d nozzle = pose_of(printer, "nozzle", kTip);
    EXPECT_LT((nozzle.translation() - kTip).norm(), 1e-9) << name << ": nozzle at " << nozzle.translation().transpose();
    EXPECT_TRUE(nozzle.linear().isIdentity(1e-12)) << name;
  }
}

TEST(PrinterModel, Ultimaker2JointValuesAreTheGcodeCoordinates) {
  const std::map<std::string, double> q = load_printer("ultimaker2").joint_values(kTip);
  EXPECT_NEAR(q.at("x"), 100.0, 1e-9);
  EXPECT_NEAR(q.at("y"), 50.0, 1e-9);
  EXPECT_NEAR(q.at("z"), 10.0, 1e-9) << "a larger G-code Z must lower the bed by as much";
  EXPECT_NEAR(q.at("x_follow"), 100.0, 1e-9) << "the rod along Y follows the head in X";
}

TEST(PrinterModel, MovingTheTipInXMovesTheHeadAndItsRodButNotTheBedOrTheOtherRod) {
  const PrinterModel printer = load_printer("ultimaker2");
  const Vec3 moved = kTip + Vec3(20.0, 0.0, 0.0);
  for (const char* link : {"nozzle", "heater_block", "head", "fan_shroud", "x_carriage"}) {
    const Vec3 shift = pose_of(printer, link, moved).translation() - pose_of(printer, link, kTip).translation();
    EXPECT_LT((shift - Vec3(20.0, 0.0, 0.0)).norm(), 1e-9) << link << " moved by " << shift.transpose();
  }
  const Vec3 rod_shift =
      pose_of(printer, "y_carriage", moved).translation() - pose_of(printer, "y_carriage", kTip).translation();
  EXPECT_LT(rod_shift.norm(), 1e-9) << "the rod along X must not move in X, moved by " << rod_shift.transpose();
  const auto before = printer.joint_values(kTip), after = printer.joint_values(moved);
  EXPECT_DOUBLE_EQ(before.at("z"), after.at("z")) << "the bed must not move";
  EXPECT_DOUBLE_EQ(before.at("y"), after.at("y"));
}

TEST(PrinterModel, RaisingTheTipLowersTheBedAndLiftsTheWholeHeadOverIt) {
  const PrinterModel printer = load_printer("ultimaker2");
  const Vec3 raised = kTip + Vec3(0.0, 0.0, 5.0);
  EXPECT_NEAR(printer.joint_values(raised).at("z") - printer.joint_values(kTip).at("z"), 5.0, 1e-9);
  for (const PrinterLink& link : printer.links()) {
    const Vec3 shift =
        pose_of(printer, link.name, raised).translation() - pose_of(printer, link.name, kTip).translation();
    EXPECT_LT((shift - Vec3(0.0, 0.0, 5.0)).norm(), 1e-9) << link.name << " moved by " << shift.transpose();
  }
}

TEST(PrinterModel, BedSlingerHeadFollowsTheTipAlthoughTheBedMovesInY) {
  const PrinterModel printer = load_printer("e3d_slim");
  const Vec3 step(7.0, -12.0, 3.0);
  for (const char* link : {"nozzle", "heater_block", "heat_sink", "fan_duct", "x_carriage"}) {
    const Vec3 shift =
        pose_of(printer, link, kTip + step).translation() - pose_of(printer, link, kTip).translation();
    EXPECT_LT((shift - step).norm(), 1e-9) << link << " moved by " << shift.transpose();
  }
  EXPECT_NEAR(printer.joint_values(kTip).at("y"), 50.0, 1e-9);
  // The X gantry moves in Z and (in the bed frame) in Y, never in X.
  const Vec3 gantry_shift =
      pose_of(printer, "x_gantry", kTip + step).translation() - pose_of(printer, "x_gantry", kTip).translation();
  EXPECT_LT((gantry_shift - Vec3(0.0, step.y(), step.z())).norm(), 1e-9) << gantry_shift.transpose();
}

TEST(PrinterModel, Ultimaker2FanShroudLiesOnThePlusXSideFourMillimetresUp) {
  const BoundingBox3 shroud = box_bounds(load_printer("ultimaker2"), "fan_shroud", kTip);
  EXPECT_GT(shroud.min.x(), kTip.x() + 3.0) << "the shroud must stay clear of the nozzle axis";
  EXPECT_NEAR(shroud.max.x(), kTip.x() + 25.0, 1e-9);
  EXPECT_NEAR(shroud.min.z(), kTip.z() + 4.0, 1e-9);
}

TEST(PrinterModel, Ultimaker2HeadBodyStartsSevenAndAHalfMillimetresAboveTheTip) {
  EXPECT_NEAR(box_bounds(load_printer("ultimaker2"), "head", kTip).min.z(), kTip.z() + 7.5, 1e-9);
}

TEST(PrinterModel, Ultimaker2GantryRodsAreThirtyFiveMillimetresAboveTheTipAcrossTheBed) {
  const PrinterModel printer = load_printer("ultimaker2");
  // y_carriage carries the rod along X, x_carriage the rod along Y.
  const std::pair<const char*, int> rods[] = {{"y_carriage", 0}, {"x_carriage", 1}};
  for (const auto& [link, along] : rods) {
    const CollisionShape& rod = link_named(printer, link).shapes.at(0);
    ASSERT_EQ(rod.type, CollisionShape::Type::Cylinder) << link;
    const Eigen::Isometry3d pose = pose_of(printer, link, kTip) * rod.origin;
    EXPECT_NEAR(pose.translation().z() - kTip.z(), 35.0, 1e-9) << link;
    const Vec3 axis = pose.linear() * Vec3::UnitZ();
    EXPECT_NEAR(std::abs(axis[along]), 1.0, 1e-9) << link << " rod axis " << axis.transpose();
    const double start = pose.translation()[along] - rod.length_mm / 2, end = start + rod.length_mm;
    EXPECT_LE(start, 0.0) << link;
    EXPECT_GE(end, 223.0) << link << " must span the 223 mm bed";
  }
}

TEST(PrinterModel, MeshPathsResolveRelativeToTheUrdfAndAsFileUris) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("nps_printer_model_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder / "parts");
  const std::filesystem::path mesh = folder / "parts" / "cone.stl";
  std::filesystem::copy_file(kSourceDir + "/urdf/meshes/ultimaker2_nozzle.stl", mesh,
                             std::filesystem::copy_options::overwrite_existing);
  const std::string urdf_path = (folder / "relative.urdf").string();
  std::ofstream(urdf_path) << small_printer_urdf(mesh_collision("parts/cone.stl"));
  const PrinterModel relative = PrinterModel::from_urdf_file(urdf_path, kSourceDir);
  EXPECT_EQ(std::filesystem::path(link_named(relative, "nozzle").shapes.at(0).mesh_path), mesh.lexically_normal());
  const PrinterModel uri = from_string(small_printer_urdf(mesh_collision("file://" + mesh.string())));
  EXPECT_EQ(std::filesystem::path(link_named(uri, "nozzle").shapes.at(0).mesh_path), mesh.lexically_normal());
  std::filesystem::remove_all(folder);
}

TEST(PrinterModel, UrdfThatDoesNotParseIsRefusedNamingTheSource) {
  expect_input_error([] { from_string("<robot name=\"broken\"><link name=\"a\">"); }, {"test printer", "does not parse"});
}

TEST(PrinterModel, MissingUrdfFileIsRefusedNamingThePath) {
  expect_input_error([] { PrinterModel::from_urdf_file("/nonexistent/printer.urdf", kSourceDir); },
                     {"/nonexistent/printer.urdf", "cannot be opened"});
}

TEST(PrinterModel, UrdfWithoutCollisionGeometryIsRefused) {
  expect_input_error([] { from_string(small_printer_urdf("")); }, {"test printer", "no collision geometry"});
}

TEST(PrinterModel, MissingMeshIsRefusedWhenThePrinterIsLoaded) {
  expect_input_error(
      [] { from_string(small_printer_urdf(mesh_collision("package://nonplanar_slicer/urdf/meshes/absent.stl"))); },
      {"nozzle", "absent.stl", "is not a file"});
  expect_input_error([] { from_string(small_printer_urdf(mesh_collision("package://other_pkg/cone.stl"))); },
                     {"package://other_pkg/cone.stl", "allowed"});
}

TEST(PrinterModel, MissingNozzleTipIsRefusedNamingIt) {
  expect_input_error([] { from_string(small_printer_urdf(box_collision(), "tip")); }, {"nozzle_tip", "test printer"});
}

TEST(PrinterModel, RevoluteJointIsRefusedNamingIt) {
  const std::string arm =
      "<link name=\"arm\"/><joint name=\"swing\" type=\"revolute\"><parent link=\"world\"/><child link=\"arm\"/>"
      "<axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  expect_input_error([&] { from_string(small_printer_urdf(box_collision(), "nozzle_tip", arm)); },
                     {"swing", "revolute", "fixed and prismatic"});
}

TEST(PrinterModel, JointsThatCannotReachEveryTipPositionAreRefused) {
  // Two joints along X cannot move the tip in Y.
  std::string urdf = small_printer_urdf(box_collision());
  urdf.replace(urdf.find("<axis xyz=\"0 1 0\"/>"), std::strlen("<axis xyz=\"0 1 0\"/>"), "<axis xyz=\"1 0 0\"/>");
  expect_input_error([&] { from_string(urdf); }, {"cannot move the nozzle tip in x, y and z", "small"});
}

}  // namespace
}  // namespace nps
