// The reconfigure servers' .cfg files (src/kestrel_nodes/cfg/) against the
// core's tunable FieldTables: every tunable value has a parameter of its
// name and type, and no parameter is left over, so a .cfg cannot drift from
// the declarations the requests are checked by. The values go through
// dynamic_reconfigure's Config and back unchanged.
#include <gtest/gtest.h>

#include <set>

#include "kestrel_config/config.hpp"
#include "kestrel_nodes/AttitudeConfig.h"
#include "kestrel_nodes/PositionConfig.h"
#include "kestrel_nodes/PredictorConfig.h"
#include "kestrel_nodes/live_tuning.hpp"
#include "shipped_config.hpp"

namespace {

using kestrel::FieldValue;

std::set<std::string> names(const std::vector<FieldValue>& v) {
  std::set<std::string> out;
  for (const FieldValue& f : v) out.insert(f.name + (f.kind == FieldValue::Kind::kNumber ? ":number" : f.kind == FieldValue::Kind::kFlag ? ":flag" : ":text"));
  return out;
}

template <class Config, class P>
void expectSameParameters(const kestrel::FieldTable<P>& table, const P& p, const char* cfg) {
  const std::vector<FieldValue> values = kestrel::fieldValues(table, p);
  Config c;
  std::string missing;
  EXPECT_TRUE(kestrel_nodes::valuesToConfig(values, c, &missing)) << cfg << " lacks: " << missing;
  EXPECT_EQ(names(kestrel_nodes::configValues(c)), names(values))
      << cfg << ": expected exactly the tunable fields (name:kind) of the table";
  // Round trip: the same numbers, flags and names come back.
  P back = p;
  kestrel::ParamCheck check(cfg);
  kestrel::setFieldValues(table, kestrel_nodes::configValues(c), back, check);
  EXPECT_TRUE(check.ok()) << check.summary();
  EXPECT_EQ(kestrel::describeChanges(table, p, back), "") << cfg << ": a value changed through the Config";
}

TEST(LiveTuningCfg, PositionCfgMatchesTheTunableTable) {
  expectSameParameters<kestrel_nodes::PositionConfig>(kestrel::PdPositionParams::tunableFields(),
                                                      shipped::ardroneChain().position, "Position.cfg");
}
TEST(LiveTuningCfg, AttitudeCfgMatchesTheTunableTable) {
  expectSameParameters<kestrel_nodes::AttitudeConfig>(kestrel::AttitudeLawParams::tunableFields(),
                                                      shipped::ardroneChain().attitude, "Attitude.cfg");
}
TEST(LiveTuningCfg, PredictorCfgMatchesTheTunableTable) {
  expectSameParameters<kestrel_nodes::PredictorConfig>(kestrel::PredictorParams::tunableFields(),
                                                       shipped::ardroneChain().predictor, "Predictor.cfg");
}

// The .cfg's own limits are infinite: dynamic_reconfigure never clamps a
// request, so an out-of-range value reaches the table's check (and is refused there).
TEST(LiveTuningCfg, TheCfgDoesNotClampSoTheTableDecides) {
  kestrel_nodes::PositionConfig c = kestrel_nodes::PositionConfig::__getDefault__();
  c.natural_frequency_x = 80.0;
  c.__clamp__();
  EXPECT_EQ(c.natural_frequency_x, 80.0) << "expected no clamping by the .cfg";
}

}  // namespace
