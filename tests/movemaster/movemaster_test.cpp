#include "vdt/movemaster/movemaster.hpp"

#include <gtest/gtest.h>

#include "support/input_error.hpp"
#include "vdt/core/error.hpp"

namespace vdt {
namespace {

UnitCommand one(const std::string& line) {
  auto c = parse_unit_line(line, "t.txt", 1);
  EXPECT_TRUE(c.has_value()) << line;
  return c.value_or(UnitCommand{});
}

std::string error_of(const std::string& text) {
  return test::input_error_of([&] { parse_movemaster(text, "t.txt"); }, "(no error)");
}

// Numbers as public clients send them and the unit answers them.
TEST(Movemaster, NumbersWithSignsDotsAndMoreDecimals) {
  EXPECT_EQ(one("MP -178.9,+2.7,+408.1,-79.9,+89.9").values,
            (std::vector<double>{-178.9, 2.7, 408.1, -79.9, 89.9}));
  EXPECT_EQ(one("MJ .5, 5., -.5, 12.3457, 0.04").values,
            (std::vector<double>{0.5, 5, -0.5, 12.3, 0}));
  EXPECT_EQ(one("MJ 0.05, -0.05, 1.25, 0, 0").values[0], 0.1);  // half away from zero
  EXPECT_EQ(one("MJ 0.05, -0.05, 1.25, 0, 0").values[1], -0.1);
  EXPECT_EQ(one("TL 0").values[0], 0);
  EXPECT_EQ(one("MO +3, C").values[0], 3);
  EXPECT_EQ(one("MO +3, C").flag, 'C');
  for (const char* bad : {"MJ ., 0, 0, 0, 0", "MJ 1.2.3, 0, 0, 0, 0", "MJ 1e2, 0, 0, 0, 0",
                          "MJ --1, 0, 0, 0, 0", "MJ 0x1, 0, 0, 0, 0"})
    EXPECT_NE(error_of(bad).find("is not a number"), std::string::npos) << bad;
}

TEST(Movemaster, LineNumbersAndComments) {
  const auto cs = parse_movemaster("' header\n10 ' pick\n20 MO 1 ' go\n\nNT\n", "t.txt");
  ASSERT_EQ(cs.size(), 3u);
  EXPECT_EQ(cs[0].label, 10);
  EXPECT_TRUE(cs[0].name.empty());
  EXPECT_EQ(cs[1].label, 20);
  EXPECT_EQ(cs[1].name, "MO");
  EXPECT_EQ(cs[1].text, "MO 1");
  EXPECT_EQ(cs[1].file_line, 3);
  EXPECT_EQ(cs[2].label, 0);
  EXPECT_EQ(error_of("2049 NT\n"), "t.txt:1: line number 2049 outside 1..2048");
  EXPECT_EQ(error_of("10\n"), "t.txt:1: line number 10 without a command");
  EXPECT_EQ(error_of("10 PD 1, 0, 0, 0, 0, 0\n"),
            "t.txt:1: PD runs only in direct mode, not as stored-program line 10");
}

// Every command of docs/movemaster.md parses in its documented form.
TEST(Movemaster, EveryCommandParses) {
  const char* forms[] = {"NT",
                         "OG",
                         "HO",
                         "DP",
                         "IP",
                         "MO 1",
                         "MO 1, O",
                         "MS 1, 5",
                         "MS 1, 5, C",
                         "MC 1, 3",
                         "MA 1, 2, O",
                         "MT 1, -40",
                         "MP 0, 300, 200, -90, 0",
                         "MJ 1, 2, 3, 4, 5",
                         "DW 0, 0, -30",
                         "HE 5",
                         "PD 1, 0, 300, 200, -90, 0",
                         "PA 1, 3, 4",
                         "PC 1",
                         "PC 1, 20",
                         "PL 5, 3",
                         "PT 1",
                         "PX 1, 2",
                         "SF 1, 2",
                         "GO",
                         "GC",
                         "GP 10, 6, 5",
                         "GF 1",
                         "SP 3",
                         "SP 3, L",
                         "TL 107",
                         "TI 5",
                         "RN",
                         "RN 10",
                         "RN 10, 90",
                         "ED",
                         "RC 5",
                         "NX",
                         "GS 500",
                         "RT",
                         "GT 20",
                         "SC 1",
                         "SC 1, -5",
                         "IC 1",
                         "DC 1",
                         "CP 1",
                         "EQ 5, 100",
                         "NE -3, 40",
                         "LG 10, 300",
                         "SM 3, 60",
                         "EA +7, 200",
                         "DA 7",
                         "NW",
                         "DL 10",
                         "DL 10, 90",
                         "ID",
                         "IN",
                         "OD 5",
                         "OT 15",
                         "OB +3",
                         "OB -3",
                         "TB +1, 80",
                         "TB -1, 80",
                         "WH",
                         "PR 5",
                         "LR 10",
                         "CR 1",
                         "DR",
                         "ER",
                         "RS",
                         "WR",
                         "TR"};
  for (const char* f : forms) {
    const UnitCommand c = one(f);
    EXPECT_TRUE(is_unit_command(c.name)) << f;
  }
  EXPECT_TRUE(is_direct_only("MP"));
  EXPECT_FALSE(is_direct_only("MO"));
}

TEST(Movemaster, MalformedLinesNameLineAndWhat) {
  EXPECT_EQ(error_of("NT\nQQ 1\n"),
            "t.txt:2: unknown command \"QQ\" (docs/movemaster.md lists the language)");
  EXPECT_EQ(error_of("gc\n"), "t.txt:1: command \"gc\" must be upper case (GC)");
  EXPECT_EQ(error_of("MO 1,\n"), "t.txt:1: empty argument 2 of MO");
  EXPECT_EQ(error_of("MO 1, 2\n"), "t.txt:1: hand flag \"2\" must be O or C");
  EXPECT_EQ(error_of("SC 100, 1\n"), "t.txt:1: counter 100 outside 1..99");
  EXPECT_EQ(error_of("OB +16\n"), "t.txt:1: bit +16 outside 0..15");
  EXPECT_EQ(error_of("EQ 40000, 10\n"), "t.txt:1: EQ argument 1 40000 outside -32768..32767");
  EXPECT_EQ(error_of("RN 1, 2, 3\n"), "t.txt:1: RN takes 0 to 2 arguments, got 3");
  EXPECT_EQ(error_of("MO -1\n"), "t.txt:1: position number: \"-1\" is not a whole number");
  EXPECT_EQ(error_of(std::string(2000, 'x')), "t.txt:1: line longer than 1024 characters");
}

TEST(Movemaster, NumberForms) {
  EXPECT_EQ(unit_number(-222.06), "-222.1");
  EXPECT_EQ(unit_number(-0.04), "0");
  EXPECT_EQ(unit_number(420), "420");
  EXPECT_EQ(unit_answer_number(2.7), "+2.7");
  EXPECT_EQ(unit_answer_number(-0.5), "-0.5");
  EXPECT_EQ(unit_answer_number(-0.04), "+0.0");
  EXPECT_EQ(round_to_tenth(12.3457), 12.3);
}

}  // namespace
}  // namespace vdt
