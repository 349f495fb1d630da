// The OpenFOAM twin's file handling (no OpenFOAM needed): the p_rgh jump is replaced in place in a
// file of OpenFOAM's own layout (the field and the other patches kept), and internal fields are
// read back as written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/foam_case.hpp"

namespace gwflow {
namespace {

TEST(Foam, PressureJumpIsReplacedInPlaceAndFieldsReadBack) {
  const auto dir = std::filesystem::temp_directory_path() / "gwflow_test_foam";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // The layout twoPhaseEulerFoam writes (abridged from a run of the rigid case, 3 cells).
  const std::string written =
      "FoamFile\n{\n    class volScalarField;\n    object p_rgh;\n}\n"
      "dimensions [1 -1 -2 0 0 0 0];\n\ninternalField   nonuniform List<scalar> \n3\n(\n100214\n100107\n100001\n)\n;\n\n"
      "boundaryField\n{\n    bottom\n    {\n        type fixedFluxPressure;\n        gradient uniform 0;\n    }\n"
      "    inlet\n    {\n        type            fixedJump;\n        patchType       cyclic;\n"
      "        jump            nonuniform List<scalar> 3(-4.7 -4.7 -4.7);\n        value           nonuniform List<scalar> 3(1 2 3);\n    }\n"
      "    outlet\n    {\n        type            fixedJump;\n        patchType       cyclic;\n        value uniform 0;\n    }\n}\n";
  const auto path = (dir / "p_rgh").string();
  std::ofstream(path) << written;
  update_pressure_jump(path, {-1.5, -2.5, -3.5});
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("jump nonuniform List<scalar> 3\n(\n-1.5\n-2.5\n-3.5\n)"), std::string::npos) << text;
  EXPECT_EQ(text.find("-4.7"), std::string::npos);
  EXPECT_NE(text.find("value           nonuniform List<scalar> 3(1 2 3);"), std::string::npos);  // kept
  EXPECT_NE(text.find("outlet"), std::string::npos);
  const auto p = read_foam_field(path);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[0][0], 100214.0);
  EXPECT_DOUBLE_EQ(p[2][0], 100001.0);
  // The jump of a written case: −ρ_mix g sin θ L_x with L_x = 1 mm (values by hand below).
  const Scene s = load_case(std::string(GWFLOW_CASES_DIR) + "/rigid_bed.toml", {});
  const auto J = pressure_jump(s, {0.0, 0.545});
  EXPECT_NEAR(J[0], -1000.0 * 9.81 * std::sin(22.0 * M_PI / 180.0) * 1e-3, 1e-12);
  EXPECT_NEAR(J[1], -(1540.0 * 0.545 + 1000.0 * 0.455) * 9.81 * std::sin(22.0 * M_PI / 180.0) * 1e-3, 1e-12);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gwflow
