// Fortran FORMAT descriptors and fixed-field input (lib/src/io/fortran_format.hpp), against the
// rules of the Fortran 2008 standard, 10.7.2 (numeric editing on input: blanks ignored, an
// exponent letter E or D or a bare sign, d implied decimals when the field has no point) and
// 10.8.5 (the scale factor kP: a real without an exponent is divided by 10^k on input), each
// expected value written out by hand or given to strtod as the decimal it must equal.
#include <boost/test/unit_test.hpp>

#include <cstdlib>

#include "io/fortran_format.hpp"
#include "flextrack/common/errors.hpp"

using namespace flextrack;
using namespace flextrack::detail;
using Kind = FortranField::Kind;

BOOST_AUTO_TEST_CASE(descriptors_expand_to_fields) {
  const FortranFormat a = parseFortranFormat("(16I5)", "f", 4, "PTRFMT");
  BOOST_TEST(a.valuesPerRecord() == 16);
  BOOST_TEST(a.allOf(Kind::Integer));
  BOOST_TEST(a.fields[15].column == 76);
  BOOST_TEST(a.recordWidth() == 80);
  const FortranFormat b = parseFortranFormat(" ( 1P , 3E26.16 ) ", "f", 4, "VALFMT");
  BOOST_TEST(b.valuesPerRecord() == 3);
  BOOST_TEST(b.allOf(Kind::Real));
  BOOST_TEST(b.fields[2].width == 26);
  BOOST_TEST(b.fields[2].decimals == 16);
  BOOST_TEST(b.fields[2].scale == 1);
  const FortranFormat c = parseFortranFormat("(1p4d20.12)", "f", 4, "VALFMT");  // no comma, lower case
  BOOST_TEST(c.valuesPerRecord() == 4);
  BOOST_TEST(c.fields[0].scale == 1);
  const FortranFormat d = parseFortranFormat("(3i9,6e21.13e3)", "f", 5, "NBLOCK");
  BOOST_TEST(d.valuesPerRecord() == 9);
  BOOST_TEST((d.fields[2].kind == Kind::Integer && d.fields[3].kind == Kind::Real));
  BOOST_TEST(d.fields[3].column == 28);
  BOOST_TEST(d.recordWidth() == 27 + 6 * 21);
  const FortranFormat e = parseFortranFormat("(2X,I3,F8.2,-1P,G10.3)", "f", 1, "x");
  BOOST_TEST(e.valuesPerRecord() == 3);
  BOOST_TEST(e.fields[1].column == 3);  // after 2X
  BOOST_TEST(e.fields[2].scale == 0);
  BOOST_TEST(e.fields[3].scale == -1);
}

BOOST_AUTO_TEST_CASE(bad_formats_name_file_line_field_and_value) {
  const std::pair<const char*, const char*> cases[] = {
      {"16I5", "expected a Fortran format in parentheses"},
      {"(2(I5))", "a nested group"},
      {"(E26)", "a real descriptor needs w.d"},
      {"(3A8)", "unsupported edit descriptor 'A'"},
      {"(I)", "has no field width"},
      {"(I5,,I5)", "an empty item between commas"},
      {"(1P)", "no numeric field"},
      {"(E10.12)", "d >= w"},
      {"(0I5)", "a repeat count of 0"},
  };
  for (const auto& [text, expect] : cases) {
    try {
      parseFortranFormat(text, "m.hb", 4, "VALFMT");
      BOOST_ERROR(std::string("no error for ") + text);
    } catch (const InputError& err) {
      const std::string what = err.what();
      BOOST_TEST(what.find(std::string("m.hb:line 4: VALFMT is '") + text + "': ") == 0, what);
      BOOST_TEST(what.find(expect) != std::string::npos, what);
    }
  }
}

BOOST_AUTO_TEST_CASE(integers) {
  long long v = 0;
  BOOST_TEST((fortranInteger("   -12", v) == FieldRead::Ok && v == -12));
  BOOST_TEST((fortranInteger(" 1 2 ", v) == FieldRead::Ok && v == 12));  // blanks ignored
  BOOST_TEST((fortranInteger("+7", v) == FieldRead::Ok && v == 7));
  BOOST_TEST((fortranInteger("     ", v) == FieldRead::Blank));
  BOOST_TEST((fortranInteger("1.0", v) == FieldRead::Bad));
  BOOST_TEST((fortranInteger("-", v) == FieldRead::Bad));
}

BOOST_AUTO_TEST_CASE(reals_by_the_input_rules) {
  const FortranField e26{Kind::Real, 26, 16, 0, 1}, p1e{Kind::Real, 26, 16, 1, 1}, f82{Kind::Real, 8, 2, 0, 1},
      p1f{Kind::Real, 25, 10, 1, 1};
  auto read = [](const std::string& s, const FortranField& f) {
    double v = 0;
    BOOST_REQUIRE(fortranReal(s, f, v) == FieldRead::Ok);
    return v;
  };
  // D exponent, as HBMAT writes it: the double nearest the decimal.
  BOOST_TEST(read("    0.261306980057003D+11", e26) == std::strtod("0.261306980057003e11", nullptr));
  BOOST_TEST(read(" -1.0500000000000000E+10", e26) == -1.05e10);
  BOOST_TEST(read("1.5-3", e26) == 1.5e-3);    // a bare-sign exponent
  BOOST_TEST(read("2.5d2", e26) == 250.0);     // lower case
  BOOST_TEST(read(" 1 2 . 5 ", e26) == 12.5);  // blanks ignored
  BOOST_TEST(read("12345", f82) == 123.45);    // d = 2 implied decimals: the decimal 123.45
  BOOST_TEST(read("12345E1", f82) == 1234.5);  // implied decimals, then the exponent
  BOOST_TEST(read("25.0", p1f) == 2.5);        // 1P: a value without an exponent / 10
  BOOST_TEST(read("2.5E+01", p1e) == 25.0);    // ... but not one with an exponent
  double v = 0;
  BOOST_TEST((fortranReal("    ", e26, v) == FieldRead::Blank));
  for (const char* bad : {"abc", "1.0E", "1.0E+", "..5", "inf", "nan", "1e400", "1.0.0", "+", "1.0x"})
    BOOST_TEST((fortranReal(bad, e26, v) == FieldRead::Bad), bad);
}

BOOST_AUTO_TEST_CASE(records_cut_by_column) {
  const FortranFormat f = parseFortranFormat("(3i9,6e21.13e3)", "f", 1, "NBLOCK");
  // CDWRITE leaves out trailing zero fields: a short line has blank fields.
  const std::vector<std::string> r = recordFields("     1002        0        0 2.0000000000000E+000", f);
  BOOST_TEST(r.size() == 9u);
  BOOST_TEST(r[3] == " 2.0000000000000E+000");
  BOOST_TEST(r[4].empty());
  // A value that fills its field abuts the one before: cut by column, not by blanks.
  const FortranFormat g = parseFortranFormat("(2E10.3)", "f", 1, "x");
  const std::vector<std::string> s = recordFields("-1.000E+00-2.000E+00", g);
  double a = 0, b = 0;
  BOOST_TEST((fortranReal(s[0], g.fields[0], a) == FieldRead::Ok && a == -1.0));
  BOOST_TEST((fortranReal(s[1], g.fields[1], b) == FieldRead::Ok && b == -2.0));
  BOOST_TEST(!hasTextPastRecord("-1.000E+00-2.000E+00   ", g));
  BOOST_TEST(hasTextPastRecord("-1.000E+00-2.000E+00 3", g));
}
