#pragma once
// The line reader of hexapodctl's CSV files (track_csv, telescope_file): blank lines and
// `#` comments skipped, fields split at commas with the 1-based column of each, and the
// "FILE:LINE:COLUMN: " prefix their errors start with.
#include <cstddef>
#include <istream>
#include <string>
#include <vector>

namespace hexapod::ctl {

struct CsvField {
  std::string text;    ///< trimmed of blanks
  std::size_t column;  ///< 1-based character column of the field's first non-blank character
};

std::vector<CsvField> splitCsvFields(const std::string& line);

class CsvLines {
 public:
  CsvLines(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {}
  /// The next line with content, split; false at the end.
  bool next(std::vector<CsvField>& fields);
  /// "FILE:LINE:COLUMN: " of the current line.
  std::string at(std::size_t column) const;
  std::size_t lineNumber() const { return line_no_; }
  /// Empty when `fields` has `expected` fields, else the error ("3 fields, the header has 4")
  /// at the first extra field or the end of the line.
  std::string countError(const std::vector<CsvField>& fields, std::size_t expected) const;

 private:
  std::istream& in_;
  std::string name_, line_;
  std::size_t line_no_ = 0;
};

}  // namespace hexapod::ctl
