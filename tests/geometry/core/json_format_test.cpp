// The "format" and "format_version" keys of every JSON output (geometry/core/json_format.h,
// docs/formats.md "Versions").
#include "geometry/core/json_format.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace rotpatch {
namespace {

using nlohmann::json;

TEST(JsonFormat, StampLeadsAnOrderedFileWithNameAndVersion) {
  nlohmann::ordered_json j;
  stampFormat(j, "report");
  j["n_p"] = 3;
  EXPECT_EQ(j.dump(), R"({"format":"rotpatch.report","format_version":"1.0","n_p":3})");
  for (const char* name :
       {"report", "layout", "patches", "config", "parts", "model", "schedule", "checks"}) {
    const FormatVersion v = formatVersionOf(name);
    EXPECT_EQ(formatVersion(name), std::to_string(v.major) + "." + std::to_string(v.minor));
    EXPECT_EQ(v.major, 1) << name;
  }
  EXPECT_THROW(formatVersionOf("sweep"), std::logic_error);
}

TEST(JsonFormat, SameMajorAnyMinorAndFilesWithoutTheKeysAreRead) {
  EXPECT_TRUE(checkFormat(json::object(), "parts", "p.json"));
  EXPECT_TRUE(checkFormat(json{{"format", "rotpatch.parts"}, {"format_version", "1.0"}}, "parts",
                          "p.json"));
  EXPECT_TRUE(checkFormat(json{{"format", "rotpatch.parts"}, {"format_version", "1.27"}}, "parts",
                          "p.json"));
  EXPECT_TRUE(checkFormat(json{{"format_version", "0.3"}}, "parts", "p.json"));
  EXPECT_TRUE(checkFormat(json::array(), "parts", "p.json"));  // the reader's own checks name it
}

TEST(JsonFormat, ANewerMajorIsRefusedInOneLineNamingTheFile) {
  Status st = checkFormat(json{{"format", "rotpatch.parts"}, {"format_version", "2.0"}}, "parts",
                          "fab/parts.json");
  EXPECT_EQ(st.code(), ErrorCode::kInvalidInput);
  EXPECT_EQ(st.message(), "fab/parts.json: format_version 2.0 is newer than this rotpatch reads (1.x)");
  EXPECT_EQ(checkFormat(json{{"format_version", "10.1"}}, "model", "m.json").message(),
            "m.json: format_version 10.1 is newer than this rotpatch reads (1.x)");
}

TEST(JsonFormat, AnotherFormatOrAMalformedVersionIsRefused) {
  EXPECT_EQ(checkFormat(json{{"format", "rotpatch.parts"}}, "patches", "run/patches.json").message(),
            "run/patches.json: format is rotpatch.parts, expected rotpatch.patches");
  EXPECT_EQ(checkFormat(json{{"format", 3}}, "patches", "p.json").message(),
            "p.json: format is not a string, expected rotpatch.patches");
  for (const char* v : {"2", "1.", ".1", "1.0.0", "v1.0", "", "1.x"})
    EXPECT_EQ(checkFormat(json{{"format_version", v}}, "report", "r.json").message(),
              std::string("r.json: format_version ") + v + " is not MAJOR.MINOR") << v;
  EXPECT_EQ(checkFormat(json{{"format_version", 1.0}}, "report", "r.json").message(),
            "r.json: format_version (not a string) is not MAJOR.MINOR");
}

}  // namespace
}  // namespace rotpatch
