#pragma once
// A comma-separated table as text: the header's names and each row's fields, every row as long
// as the header and ended by a newline (a ragged row, or a last row cut before its end of line, is
// an error naming the file and line). Empty lines are skipped and a CRLF file reads as LF. What a field means — a number, text, empty — is the caller's to decide:
// Profiles::read_csv wants every field a number or empty; `gwflow shear --points` wants numbers only
// in the columns it reads.
#include <string>
#include <vector>

namespace gwflow {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // each row's line number in the file (the header is line 1)
  std::string path;        // the file, for messages
  int column(const std::string& name) const;  // its index, −1 if absent
  // The field of row `row` in column `col` as a finite number; an empty field is NaN (the missing
  // value) where `empty_allowed`. Throws std::runtime_error "PATH:LINE: column 'NAME': 'TEXT' is not
  // a finite number" for text, "nan" or "inf" (a reader never drops what it cannot read).
  double number(size_t row, size_t col, bool empty_allowed) const;
};

// The text as a number where all of it is one (strtod's syntax), else false.
bool parse_number(const std::string& text, double& value);

// Throws std::runtime_error ("PATH: cannot open", "PATH: empty file", "PATH:LINE: n fields, header has m",
// "PATH:LINE: the last row has no end of line …").
CsvTable read_csv_table(const std::string& path);

}  // namespace gwflow
