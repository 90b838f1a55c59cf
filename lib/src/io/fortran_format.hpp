#pragma once
// Fortran FORMAT descriptors of fixed-field text files, as the Harwell-Boeing header gives them
// ("(16I5)", "(1P,3E26.16)", "(d25.15)") and as ANSYS's NBLOCK gives its own
// ("(3i9,6e21.13e3)"): the parsed fields of one record and the input conversion of one field
// (Fortran 2008, 10.7.2: blanks in a numeric field are ignored, BLANK='NULL'; a real without a
// decimal point has d implied decimals; an exponent may be E, D or a bare sign, "1.5-3"; the
// scale factor kP divides a real without an exponent by 10^k). Internal to the library
// (read_ansys_hbmat.cpp).

#include <string>
#include <vector>

namespace flextrack::detail {

struct FortranField {
  enum class Kind { Integer, Real, Skip } kind = Kind::Integer;
  int width = 0;     // columns
  int decimals = 0;  // d of Ew.d, Dw.d, Fw.d, Gw.d (implied decimals when there is no point)
  int scale = 0;     // the scale factor kP in force
  int column = 1;    // first column (1-based) within the record
};

struct FortranFormat {
  std::string text;                  // as given, for messages
  std::vector<FortranField> fields;  // one record, repeat counts expanded, X included
  /// Number of Integer or Real fields of a record.
  int valuesPerRecord() const;
  /// True when every value field is of kind k.
  bool allOf(FortranField::Kind k) const;
  /// Columns one record spans.
  int recordWidth() const;
};

/// Parses a format "( item, item, ... )" with items [r]Iw[.m], [r]Ew.d[Ee], [r]ESw.d[Ee],
/// [r]ENw.d[Ee], [r]Dw.d, [r]Fw.d, [r]Gw.d[Ee], nX and the scale factor kP (alone or before
/// a descriptor, "1P3E26.16"), case-insensitive. Anything else (nested groups, A, L, T, /,
/// BN/BZ, a missing width) throws InputError(file, "line N", what + " is '" + text + "': "
/// + the reason).
FortranFormat parseFortranFormat(const std::string& text, const std::string& file, int line,
                                 const std::string& what);

/// The text of the value fields of one record (the line's columns of each field; columns past
/// the end of the line are blank), in order.
std::vector<std::string> recordFields(const std::string& line, const FortranFormat& f);

/// True when `line` has a non-blank character past the columns of the record's fields.
bool hasTextPastRecord(const std::string& line, const FortranFormat& f);

enum class FieldRead { Ok, Blank, Bad };

/// An integer field (blanks ignored). Blank: an all-blank field (Fortran reads 0).
FieldRead fortranInteger(const std::string& field, long long& out);

/// A real field read with `f` (E, D, F, G input rules above). Blank: an all-blank field.
/// Bad: not a number, or not finite.
FieldRead fortranReal(const std::string& field, const FortranField& f, double& out);

}  // namespace flextrack::detail
