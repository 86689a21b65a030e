// json_text(): nlohmann's dump(2) layout with the project's one number format.
#include "../src/json_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace rovsmc::detail {
namespace {

TEST(JsonText, IsDumpTwoWithShortestRoundTripNumbers) {
  Json j;
  j["name"] = "antsmc";
  j["whole"] = 50.0;       // dump(): 50.0
  j["small"] = 1e-05;      // dump(): 1e-05 as well
  j["step"] = 0.0002;      // to_chars' shortest form
  j["third"] = 1.0 / 3.0;  // every digit kept
  j["count"] = 12;
  j["seed"] = std::uint64_t{18446744073709551615u};
  j["flag"] = true;
  j["list"] = {1.5, "a"};
  j["empty_object"] = Json::object();
  j["empty_list"] = Json::array();
  EXPECT_EQ(json_text(j),
            "{\n"
            "  \"name\": \"antsmc\",\n"
            "  \"whole\": 50,\n"
            "  \"small\": 1e-05,\n"
            "  \"step\": 2e-04,\n"
            "  \"third\": 0.3333333333333333,\n"
            "  \"count\": 12,\n"
            "  \"seed\": 18446744073709551615,\n"
            "  \"flag\": true,\n"
            "  \"list\": [\n"
            "    1.5,\n"
            "    \"a\"\n"
            "  ],\n"
            "  \"empty_object\": {},\n"
            "  \"empty_list\": []\n"
            "}\n");
  // Without floating-point numbers it is dump(2) to the byte.
  Json plain = j;
  for (const char* key : {"whole", "small", "step", "third", "list"}) plain.erase(key);
  EXPECT_EQ(json_text(plain), plain.dump(2) + "\n");
}

TEST(JsonText, NonFiniteIsNullAndEveryNumberReadsBackExactly) {
  Json j = Json::array();
  j.push_back(std::nan(""));
  j.push_back(std::numeric_limits<double>::infinity());
  j.push_back(-std::numeric_limits<double>::infinity());
  EXPECT_EQ(json_text(j), "[\n  null,\n  null,\n  null\n]\n");
  for (const double v : {0.1, -2.5e-300, 6.02214076e23, 4.9e-324, 123456789.125}) {
    const Json back = Json::parse(json_text(Json::array({v})));
    EXPECT_EQ(back[0].get<double>(), v);
  }
}

TEST(JsonText, StringsAreEscapedAndInvalidUtf8IsReplacedNotThrown) {
  const Json j = {{"quote \" back \\ tab \t", std::string("bad \xff byte")}};
  EXPECT_EQ(json_text(j), "{\n  \"quote \\\" back \\\\ tab \\t\": \"bad \xef\xbf\xbd byte\"\n}\n");
}

}  // namespace
}  // namespace rovsmc::detail
