#pragma once
// NASTRAN bulk data cards (small field, large field, free field) as read by the DMIG punch
// reader (read_dmig.cpp). Internal to the library.
//
// Layout (MSC Nastran Quick Reference Guide, "Bulk Data Entry format"; the same in NX/Simcenter
// Nastran and in NASTRAN-95's User's Manual, Sec. 2.4.1):
//   small field: 10 fields of 8 columns; field 1 (columns 1-8) the name, fields 2-9 (9-72)
//     data, field 10 (73-80) the continuation marker (ignored here: continuations are the
//     lines that follow, the punch order).
//   large field: the name ends with '*' ("DMIG*", "GRID   *"); fields 2-5 are 16 columns
//     (9-72), so one card line holds 4 data fields; a continuation line starts with '*'.
//   free field: fields separated by commas ("GRID,101,,0.,0.,0.").
//   A continuation line starts with '+', '*', ',' or a blank field 1. '$' starts a comment.
// Because fixed fields are cut by column, a value that fills its field and abuts the one
// before ("1-1.866666647D+07": component 1, then the value) is read as two fields.
// Reals: "1.", "-2.5E+3", "2.5D+03" (Fortran double), "2.5+3" / "7.-4" (the exponent without
// E, as NASTRAN writes in 8-column fields).

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace flextrack::detail {

struct NastranCard {
  std::string name;                 // upper case, without '*'
  /// Data fields (field 2 onwards of every line), trimmed: the first size() of them (the
  /// vector keeps its strings between the cards forEachNastranCard reuses it for).
  std::vector<std::string> fields;
  std::vector<int> lines;           // the line of each field
  std::size_t count = 0;            // fields in use
  int line = 0;                     // first line
  std::string file;

  std::size_t size() const { return count; }
  /// Field k (0-based data field), "" past the end.
  const std::string& at(std::size_t k) const;
  int lineOf(std::size_t k) const { return k < count ? lines[k] : count == 0 ? line : lines[count - 1]; }
  /// Field k as an integer; `what` names it in the message ("GJ (column grid)"); blank gives
  /// `blank` if allowed (allow_blank) else an InputError.
  long long integer(std::size_t k, const std::string& what, bool allow_blank = false, long long blank = 0) const;
  /// Field k as a NASTRAN real (see above); blank gives `blank` if allowed.
  double real(std::size_t k, const std::string& what, bool allow_blank = false, double blank = 0) const;
  [[noreturn]] void fail(std::size_t k, const std::string& message) const;
};

/// The cards of a bulk data file or punch file, in order. Lines before "BEGIN BULK" (when the
/// file has one) and from "ENDDATA" on are skipped. Only cards named in `wanted` are kept
/// (their continuations with them).
std::vector<NastranCard> readNastranCards(const std::string& path, const std::vector<std::string>& wanted);

/// The same cards one at a time, without holding the file or its cards: `visit` gets each
/// wanted card once it is complete (one NastranCard object, refilled for the next card). The
/// file is read twice (the first time only to find the last "BEGIN BULK").
void forEachNastranCard(const std::string& path, const std::vector<std::string>& wanted,
                        const std::function<void(const NastranCard&)>& visit);

}  // namespace flextrack::detail
