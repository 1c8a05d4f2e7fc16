// configs/default.yaml on objects it has no config for (issue 24's small
// variant; the full one is `make acceptance`): the YCB sugar box, 175 mm tall
// on a 49 mm footprint (a push at the default height of the milk box tipped
// it), and the cracker box, with their ycb_mass.json masses, in the fast
// variant of the end-to-end test. The push scale is derived from what the
// camera sees and written to derived.yaml; the figures come from metrics.json,
// computed against the truth after the run.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "../support/shared_data.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

struct UnseenObject {
  const char* name;
  double mass;  // kg, ycb_mass.json
};

class UnseenObjectRun : public ::testing::TestWithParam<UnseenObject> {};

TEST_P(UnseenObjectRun, TheDefaultConfigModelsItCompletely) {
  const fs::path mesh = sharedDataFolder() / "ycb" / GetParam().name / "textured.obj";
  if (!fs::exists(mesh)) GTEST_SKIP() << mesh.string() << " is absent: set AOM_SHARED_DATA to ../shared/data to run this test";
  TempFolder folder(std::string("unseen_") + GetParam().name);
  const fs::path out = folder.path() / "run";
  std::ostringstream command;
  command << kFastDefaultRun << "--set world.object=mesh:" << mesh.string()
          << " --set world.mass=" << GetParam().mass << " --out " << out.string();
  const CommandResult result = runAom(command.str());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  nlohmann::json metrics;
  std::ifstream(out / "metrics.json") >> metrics;
  std::cout << GetParam().name << ": loops " << metrics["loops"] << ", complete " << metrics["complete"] << " ("
            << metrics["stop_reason"] << "), completeness at 3 mm " << metrics["completeness_3mm"] << ", F-score "
            << metrics["fscore_3mm"] << "\n";
  EXPECT_TRUE(metrics["complete"].get<bool>()) << metrics["stop_reason"];
  EXPECT_GE(metrics["loops"].get<int>(), 2);
  EXPECT_GE(metrics["completeness_3mm"].get<double>(), 0.95);
  std::ifstream derived(out / "derived.yaml");
  std::stringstream text;
  text << derived.rdbuf();
  EXPECT_NE(text.str().find("push_planner.push_height:"), std::string::npos) << text.str();
}

INSTANTIATE_TEST_SUITE_P(Ycb, UnseenObjectRun,
                         ::testing::Values(UnseenObject{"sugar_box", 0.514}, UnseenObject{"cracker_box", 0.411}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace aom::test
