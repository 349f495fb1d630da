#include "gwflow/io/csv_table.hpp"

#include <fmt/core.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gwflow {

namespace {
std::vector<std::string> split(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end && *end == '\0';
}

double CsvTable::number(size_t row, size_t col, bool empty_allowed) const {
  const std::string& text = rows.at(row).at(col);
  if (text.empty() && empty_allowed) return NAN;
  double v;
  if (!parse_number(text, v) || !std::isfinite(v))
    throw std::runtime_error(fmt::format("{}:{}: column '{}': '{}' is not a finite number{}", path, lines.at(row), header.at(col),
                                         text, empty_allowed ? " (an empty field is the missing value)" : ""));
  return v;
}

int CsvTable::column(const std::string& name) const {
  for (size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return static_cast<int>(k);
  return -1;
}

CsvTable read_csv_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file");
  CsvTable t;
  t.path = path;
  t.header = split(line);
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty() || line == "\r") continue;
    // Every whole row ends with a newline (every writer of these files ends it so): a last one
    // without is a file cut mid-row, whose last number may have lost digits and still parse.
    if (in.eof())
      throw std::runtime_error(fmt::format("{}:{}: the last row has no end of line: the file looks cut in the middle "
                                           "of that row (if the row is whole, end it with a newline)",
                                           path, row));
    auto cells = split(line);
    if (cells.size() != t.header.size())
      throw std::runtime_error(fmt::format("{}:{}: {} fields, header has {}", path, row, cells.size(), t.header.size()));
    t.rows.push_back(std::move(cells));
    t.lines.push_back(row);
  }
  return t;
}

}  // namespace gwflow
