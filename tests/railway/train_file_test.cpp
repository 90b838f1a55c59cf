// Tests of the train file reader (railway/train_file.hpp): a file read back as written, and
// each kind of bad content rejected with the file, the line and the value in the message.
#include <boost/test/unit_test.hpp>

#include "flextrack/common/errors.hpp"
#include "flextrack/railway/train_file.hpp"

#include <string>

using namespace flextrack;

namespace {

/// The message of the InputError that parsing `text` throws ("" if none).
std::string errorOf(const std::string& text) {
  try {
    parseTrainFile(text, "t.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

BOOST_AUTO_TEST_CASE(reads_axles_in_kN_and_N) {
  const auto a = parseTrainFile("# a two-bogie wagon\nposition [m], load [kN]\n0, 225\n1.8, 225\n\n14.2,225\n16, 225.5\n",
                                "t.csv");
  BOOST_TEST_REQUIRE(a.size() == 4u);
  BOOST_TEST(a[1].position == 1.8);
  BOOST_TEST(a[3].position == 16.0);
  BOOST_TEST(a[0].load == 225e3);
  BOOST_TEST(a[3].load == 225.5 * 1e3);
  const auto b = parseTrainFile("Position [m] , Load [N]\r\n0, 1000\r\n2.5, 2000\r\n", "t.csv");
  BOOST_TEST_REQUIRE(b.size() == 2u);
  BOOST_TEST(b[1].load == 2000.0);
}

BOOST_AUTO_TEST_CASE(header_is_required_and_checked) {
  std::string e = errorOf("0, 170\n3, 170\n");
  BOOST_TEST(contains(e, "t.csv:line 1"));
  BOOST_TEST(contains(e, "found \"0, 170\""));
  e = errorOf("position [mm], load [kN]\n0, 170\n");
  BOOST_TEST(contains(e, "position [mm]"));
  BOOST_TEST(contains(e, "position [m], load [kN]"));
  e = errorOf("position [m], load [t]\n0, 17\n");
  BOOST_TEST(contains(e, "load [t]"));
  BOOST_TEST(contains(errorOf("# nothing\n\n"), "no header"));
  BOOST_TEST(contains(errorOf("position [m], load [kN]\n"), "no axle"));
}

BOOST_AUTO_TEST_CASE(bad_lines_name_line_and_value) {
  std::string e = errorOf("position [m], load [kN]\n0, 170\n3, abc\n");
  BOOST_TEST(contains(e, "t.csv:line 3"));
  BOOST_TEST(contains(e, "3, abc"));
  e = errorOf("position [m], load [kN]\n0, 170\n3\n");
  BOOST_TEST(contains(e, "line 3"));
  e = errorOf("position [m], load [kN]\n0, 170\n3, 170, 2\n");
  BOOST_TEST(contains(e, "line 3"));
  e = errorOf("position [m], load [kN]\n0.5, 170\n");
  BOOST_TEST(contains(e, "line 2"));
  BOOST_TEST(contains(e, "found position 0.5, expected 0"));
  e = errorOf("position [m], load [kN]\n0, 170\n3, 170\n3, 170\n");
  BOOST_TEST(contains(e, "line 4"));
  BOOST_TEST(contains(e, "greater than the previous"));
  e = errorOf("position [m], load [kN]\n0, 170\n3, -170\n");
  BOOST_TEST(contains(e, "line 3"));
  BOOST_TEST(contains(e, "found load -170"));
  e = errorOf("position [m], load [kN]\n0, 170\n3, inf\n");
  BOOST_TEST(contains(e, "line 3"));
}

BOOST_AUTO_TEST_CASE(missing_file) {
  BOOST_CHECK_THROW(readTrainFile("/nonexistent/train.csv"), InputError);
}
