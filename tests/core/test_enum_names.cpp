// The enums' name tables (fieldcal/base/enum_names.h): every name round-trips, aliases and
// refusals are those of the parsers before the tables, and the generated lists are the
// messages' words (the table formats' functions are in fieldcal::bake and ::import, which
// tests/bake and tests/import run; their tables are checked here).
#include <gtest/gtest.h>

#include "fieldcal/bake/table.h"
#include "fieldcal/base/unit_names.h"
#include "fieldcal/import/import.h"
#include "fieldcal/model/model_names.h"

using namespace fieldcal;

namespace {
template <class E, std::size_t N, class Name, class Parse>
void roundTrips(const NameTable<E> (&table)[N], Name name, Parse parse) {
  for (const auto& row : table) {
    EXPECT_TRUE(parse(row.name) == row.value) << row.name;
    EXPECT_TRUE(parse(name(row.value)) == row.value) << row.name;
  }
  EXPECT_FALSE(parse("").has_value());
  EXPECT_FALSE(parse("nonsense").has_value());
}
}  // namespace

TEST(EnumNames, EveryNameRoundTrips) {
  roundTrips(kUnitNames, unitName, parseUnit);
  roundTrips(kTargetNames, targetName, parseTarget);
  roundTrips(kPolyTailNames, polyName, parsePoly);
  roundTrips(kModelFormNames, modelFormName, parseModelForm);
  roundTrips(kPartOriginNames, partOriginName, parsePartOrigin);
  roundTrips(kSelectionRuleNames, selectionRuleName, parseSelectionRule);
  for (R2Method m : {R2Method::Franke, R2Method::Loocv, R2Method::Tracks, R2Method::Auto})
    EXPECT_TRUE(parseR2Method(r2MethodName(m)) == m);
}

TEST(EnumNames, AliasesAndSpellingsAreTheParsersOwn) {
  EXPECT_TRUE(parseUnit(" In CH ") == Unit::Inch);  // blanks anywhere and case ignored
  EXPECT_TRUE(parseUnit("FEET") == Unit::Foot);
  EXPECT_TRUE(parseUnit("foot") == Unit::Foot);
  EXPECT_STREQ(unitName(Unit::Foot), "ft");
  EXPECT_TRUE(parseSelectionRule("min") == SelectionRule::Minimum);
  EXPECT_TRUE(parseSelectionRule("1se") == SelectionRule::OneStandardError);
  EXPECT_STREQ(r2MethodName(R2Method::Fixed), "fixed");
  EXPECT_FALSE(parseR2Method("fixed").has_value());  // a fixed R^2 is given as a number
  EXPECT_FALSE(parseTarget("Position").has_value());  // the model's names are exact
  // A value no row has (cast from an integer) keeps the old functions' fallbacks.
  EXPECT_STREQ(unitName(static_cast<Unit>(99)), "cm");
  EXPECT_STREQ(targetName(static_cast<Target>(99)), "displacement");
  EXPECT_STREQ(partOriginName(static_cast<PartOrigin>(99)), "default");
  EXPECT_STREQ(selectionRuleName(static_cast<SelectionRule>(99)), "one_standard_error");
}

TEST(EnumNames, ListsAreTheMessagesWords) {
  EXPECT_EQ(namesList(kUnitNames, ", ", " or "), "mm, cm, m, in or ft");
  EXPECT_EQ(namesList(kUnitNames, ", "), "mm, cm, m, in, ft");
  EXPECT_EQ(namesList(kUnitNames, "|"), "mm|cm|m|in|ft");
  EXPECT_EQ(namesList(kModelFormNames, ", ", " or "), "interpolant, none, rigid or affine");
  EXPECT_EQ(namesList(kTargetNames, ", ", " or "), "position or displacement");
  EXPECT_EQ(namesList(kPolyTailNames, ", ", " or "), "none, constant or linear");
  EXPECT_EQ(namesList(kPartOriginNames, ", ", " or "), "user, default or chosen");
  EXPECT_EQ(namesList(kSelectionRuleNames, ", ", " or "), "minimum or one_standard_error");
  EXPECT_EQ(namesList(bake::kFormatNames, "|"), "covise|vrjuggler|mha");
  EXPECT_EQ(namesList(import::kFormatNames, ", ", " or "), "vrjuggler, covise or fcsv");
}
