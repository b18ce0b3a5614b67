// Hostile URDF text: what used to crash the process inside the XML parser, or load a model with
// limits no robot has, is a ModelError naming the file and the element.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/urdf.hpp"

namespace {

std::string loadError(const std::string& xml) {
  try {
    wbik::loadUrdfString(xml);
  } catch (const wbik::ModelError& e) {
    return e.what();
  }
  return "(loaded)";
}

std::string oneJoint(const std::string& limit) {
  return "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"elbow\" "
         "type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>" +
         limit + "</joint></robot>";
}

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "in: " << (text)

TEST(HostileUrdf, HundredThousandNestedElementsAreAModelErrorNotAStackOverflow) {
  std::string xml = "<robot name=\"r\">";
  for (int i = 0; i < 100000; ++i)
    xml += "<a>";
  for (int i = 0; i < 100000; ++i)
    xml += "</a>";
  xml += "</robot>";
  EXPECT_CONTAINS(loadError(xml), "nested more than");
  EXPECT_CONTAINS(loadError(xml), "<urdf string>");
  // Unclosed, as a truncated file would be.
  std::string unclosed;
  for (int i = 0; i < 100000; ++i)
    unclosed += "<a b='c'>";
  EXPECT_CONTAINS(loadError(unclosed), "nested more than");
}

TEST(HostileUrdf, NestingIsCountedOnElementsOnly) {
  // Self-closing elements, comments, CDATA, declarations and '>' or '/' in attribute values do
  // not nest.
  std::string padding;
  for (int i = 0; i < 5000; ++i)
    padding += "<!-- <a><b> --><![CDATA[<c><d>]]><e x=\"1 > 0\" y='</f>'/>";
  const std::string xml = "<?xml version=\"1.0\"?><!DOCTYPE robot><robot name=\"r\">" + padding +
                          "<link name=\"a\"/></robot>";
  EXPECT_EQ(wbik::loadUrdfString(xml).numFrames(), 1);
}

TEST(HostileUrdf, AFileLargerThanAnyRobotIsRefusedBeforeParsing) {
  const std::string big(33u << 20, ' ');
  EXPECT_CONTAINS(loadError("<robot name=\"r\"><link name=\"a\"/></robot>" + big), "more than the");
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "wbik_test_hostile_large.urdf";
  {
    std::ofstream file(path, std::ios::binary);
    file << "<robot name=\"r\"><link name=\"a\"/></robot>" << big;
  }
  try {
    wbik::loadUrdfFile(path.string());
    ADD_FAILURE() << "loaded";
  } catch (const wbik::ModelError& e) {
    EXPECT_CONTAINS(e.what(), path.string());
    EXPECT_CONTAINS(e.what(), "bytes");
  }
  std::filesystem::remove(path);
}

TEST(HostileUrdf, LimitsNoRobotHasAreRefusedNamingTheJoint) {
  const std::string effort =
      loadError(oneJoint("<limit lower=\"-1\" upper=\"1\" effort=\"-5\" velocity=\"1\"/>"));
  EXPECT_CONTAINS(effort, "joint 'elbow'");
  EXPECT_CONTAINS(effort, "effort");
  EXPECT_CONTAINS(effort, "<urdf string>");
  EXPECT_CONTAINS(loadError(oneJoint("<limit lower=\"-1\" upper=\"1\" effort=\"nan\" "
                                     "velocity=\"1\"/>")),
                  "effort");
  EXPECT_CONTAINS(loadError(oneJoint("<limit lower=\"-1\" upper=\"1\" effort=\"1\" "
                                     "velocity=\"-1\"/>")),
                  "negative velocity limit");
  EXPECT_CONTAINS(loadError(oneJoint("<limit lower=\"1\" upper=\"-1\" effort=\"1\" "
                                     "velocity=\"1\"/>")),
                  "above upper limit");
  EXPECT_CONTAINS(loadError(oneJoint("<limit lower=\"nan\" upper=\"1\" effort=\"1\" "
                                     "velocity=\"1\"/>")),
                  "elbow");
  EXPECT_CONTAINS(loadError(oneJoint("<limit lower=\"-1\" upper=\"1\" effort=\"1\" "
                                     "velocity=\"nan\"/>")),
                  "elbow");
  // Zero effort ("not given") is fine, as is an infinite one.
  EXPECT_EQ(wbik::loadUrdfString(
                oneJoint("<limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"1\"/>"))
                .nv(),
            1);
}

TEST(HostileUrdf, TheLimitsLetEveryRealRobotThrough) {
  for (const std::filesystem::path& dir :
       {std::filesystem::path(WBIK_MODELS_DIR), std::filesystem::path(WBIK_SHARED_URDF_DIR)}) {
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".urdf") continue;
      SCOPED_TRACE(entry.path().string());
      EXPECT_NO_THROW(wbik::loadUrdfFile(entry.path().string()));
    }
  }
}

}  // namespace
