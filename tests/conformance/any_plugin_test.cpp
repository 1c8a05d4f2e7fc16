// Checks every plugin of every kind must pass: a sound descriptor, and
// construction + configuration with its defaults (or its conformance config).
#include <regex>

#include <gtest/gtest.h>

#include "conformance_support.hpp"

namespace aom::conformance {
namespace {

class AnyPlugin : public PluginSuite {};

TEST_P(AnyPlugin, DescribesItselfCompletely) {
  Host host(GetParam());
  const auto& entry = host.entry();
  EXPECT_TRUE(std::regex_match(entry.version, std::regex("[0-9]+\\.[0-9]+\\.[0-9]+.*"))) << entry.version;
  EXPECT_FALSE(entry.summary.empty()) << "give the plugin a kSummary";
  for (const auto& spec : entry.schema.specs()) EXPECT_FALSE(spec.description.empty()) << spec.key << " has no description";
}

TEST_P(AnyPlugin, IsConstructedAndConfiguredAsItsDeclaredKind) {
  Host host(GetParam());  // throws, failing the test, if construction or configure fails
  EXPECT_EQ(std::string(host.plugin().kind()), host.entry().kind);
  EXPECT_TRUE(host.plugin().configured());
}

// Resume: what one instance saves, a freshly configured one reads back whole
// (no bytes left over or missing) and saves again unchanged.
TEST_P(AnyPlugin, ItsSavedStateRestoresIntoAFreshInstance) {
  Host original(GetParam()), fresh(GetParam());
  const std::string state = original.plugin().saveState();
  fresh.plugin().restoreState(state);
  EXPECT_EQ(fresh.plugin().saveState(), state);
}

INSTANTIATE_TEST_SUITE_P(Found, AnyPlugin, ::testing::ValuesIn(pluginsOfKind("")),
                         nameOf);

}  // namespace
}  // namespace aom::conformance
