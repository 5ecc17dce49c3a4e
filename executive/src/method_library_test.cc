#include "asv/executive/method_library.h"

#include <gtest/gtest.h>

#include "asv/core/io.h"

namespace asv::executive {
namespace {

TEST(MethodLibrary, DefaultParsesAndHasEveryRequiredGoal) {
  const MethodLibrary& lib = MethodLibrary::Default();
  for (GoalKind g : {GoalKind::kTakeOff, GoalKind::kLand, GoalKind::kHover, GoalKind::kGoTo, GoalKind::kInspect,
                     GoalKind::kVisualInspect, GoalKind::kPhysicalInspect, GoalKind::kReturnHome}) {
    EXPECT_FALSE(lib.MethodsFor(g).empty()) << GoalName(g);
  }
}

TEST(MethodLibrary, CompiledInTextEqualsExecutiveMethodsYaml) {
  auto file = ReadFile(std::string(ASV_SOURCE_DIR) + "/executive/methods.yaml");
  ASSERT_TRUE(file.ok()) << file.status().message();
  EXPECT_EQ(*file, MethodLibrary::DefaultText());
}

TEST(MethodLibrary, VisualAndPhysicalInspectUseTheirMacroActionsInOrder) {
  const MethodLibrary& lib = MethodLibrary::Default();
  const Method* pi = lib.MethodsFor(GoalKind::kPhysicalInspect).front();
  std::vector<MacroKind> acts;
  for (const auto& s : pi->body) {
    if (!s.is_goal) acts.push_back(s.action);
  }
  EXPECT_EQ(acts, (std::vector<MacroKind>{MacroKind::kApproach, MacroKind::kDock, MacroKind::kSlide,
                                          MacroKind::kUndock}));
  const Method* vi = lib.MethodsFor(GoalKind::kVisualInspect).front();
  EXPECT_EQ(vi->body.back().action, MacroKind::kScan);
}

std::string Minimal(const std::string& extra) {
  std::string s = "methods:\n";
  for (const char* g : {"TakeOff", "Land", "Hover", "GoTo", "Inspect", "VisualInspect", "PhysicalInspect", "ReturnHome"}) {
    s += std::string("  - {name: m_") + g + ", goal: " + g + ", body: [{action: hover}]}\n";
  }
  return s + extra;
}

TEST(MethodLibrary, MinimalLibraryParses) {
  auto lib = MethodLibrary::Parse(Minimal(""), "lib.yaml");
  ASSERT_TRUE(lib.ok()) << lib.status().message();
  EXPECT_EQ(lib->methods().size(), 8u);
}

TEST(MethodLibrary, RejectsUnknownKeyWithLine) {
  auto lib = MethodLibrary::Parse(Minimal("  - {name: x, goal: Hover, body: [], contxt: landed}\n"), "lib.yaml");
  ASSERT_FALSE(lib.ok());
  EXPECT_NE(lib.status().message().find("unknown key"), std::string::npos) << lib.status().message();
  EXPECT_NE(lib.status().message().find("lib.yaml:10"), std::string::npos) << lib.status().message();
}

TEST(MethodLibrary, RejectsUnknownGoalActionAndAtom) {
  auto a = MethodLibrary::Parse(Minimal("  - {name: x, goal: Fly, body: []}\n"), "lib.yaml");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("unknown goal 'Fly'"), std::string::npos);
  auto b = MethodLibrary::Parse(Minimal("  - {name: x, goal: Hover, body: [{action: juggle}]}\n"), "lib.yaml");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("unknown macro-action 'juggle'"), std::string::npos);
  auto c = MethodLibrary::Parse(Minimal("  - {name: x, goal: Hover, context: \"flying\", body: []}\n"), "lib.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("unknown belief 'flying'"), std::string::npos);
}

TEST(MethodLibrary, RejectsGoalWithoutMethod) {
  auto lib = MethodLibrary::Parse("methods:\n  - {name: a, goal: Hover, body: []}\n", "lib.yaml");
  ASSERT_FALSE(lib.ok());
  EXPECT_NE(lib.status().message().find("no method achieves goal"), std::string::npos);
}

TEST(MethodLibrary, RejectsCycleInGoalGraph) {
  auto lib = MethodLibrary::Parse(Minimal("  - {name: loop1, goal: GoTo, body: [{goal: Inspect}]}\n"
                                          "  - {name: loop2, goal: Inspect, body: [{goal: GoTo}]}\n"),
                                  "lib.yaml");
  ASSERT_FALSE(lib.ok());
  EXPECT_NE(lib.status().message().find("cycle"), std::string::npos) << lib.status().message();
}

TEST(MethodLibrary, RejectsStepWithBothGoalAndAction) {
  auto lib = MethodLibrary::Parse(Minimal("  - {name: x, goal: Hover, body: [{goal: Land, action: hover}]}\n"),
                                  "lib.yaml");
  ASSERT_FALSE(lib.ok());
}

TEST(Condition, ParsesConjunctionsAndEvaluates) {
  auto c = Condition::Parse("airborne & !docked");
  ASSERT_TRUE(c.ok());
  Beliefs b;
  b.landed = false;
  EXPECT_TRUE(c->Holds(b));
  b.docked = true;
  EXPECT_FALSE(c->Holds(b));
  b.docked = false;
  b.landed = true;
  EXPECT_FALSE(c->Holds(b));
  EXPECT_EQ(c->ToString(), "airborne & !docked");
  EXPECT_TRUE(Condition::Parse("true")->literals.empty());
}

}  // namespace
}  // namespace asv::executive
