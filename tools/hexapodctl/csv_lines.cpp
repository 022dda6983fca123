#include "csv_lines.hpp"

namespace hexapod::ctl {

std::vector<CsvField> splitCsvFields(const std::string& line) {
  std::vector<CsvField> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(',', start);
    std::string f = line.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::size_t b = f.find_first_not_of(" \t\r");
    const std::size_t e = f.find_last_not_of(" \t\r");
    const std::size_t col = start + (b == std::string::npos ? 0 : b) + 1;
    out.push_back({b == std::string::npos ? std::string() : f.substr(b, e - b + 1), col});
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

bool CsvLines::next(std::vector<CsvField>& fields) {
  while (std::getline(in_, line_)) {
    ++line_no_;
    const auto first = line_.find_first_not_of(" \t\r");
    if (first == std::string::npos || line_[first] == '#') continue;
    fields = splitCsvFields(line_);
    return true;
  }
  return false;
}

std::string CsvLines::at(std::size_t column) const {
  return name_ + ":" + std::to_string(line_no_) + ":" + std::to_string(column) + ": ";
}

std::string CsvLines::countError(const std::vector<CsvField>& fields, std::size_t expected) const {
  if (fields.size() == expected) return {};
  return at(fields.size() > expected ? fields[expected].column : line_.size() + 1) +
         std::to_string(fields.size()) + " fields, the header has " + std::to_string(expected);
}

}  // namespace hexapod::ctl
