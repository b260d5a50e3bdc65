#include "common/csv.h"

#include <fstream>
#include <system_error>

#include "mocap/text.h"
#include "util/error.h"
#include "util/safe_file.h"

namespace tclvm::experiments {

namespace fs = std::filesystem;

namespace {
std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';  // a quote inside a quoted field is doubled
    q += c;
  }
  q += '"';
  return q;
}
void check_fields(const fs::path& file, const std::vector<std::string>& header, const std::vector<std::string>& row) {
  if (row.size() != header.size())
    throw Error("CSV row of " + file.string() + ": " + std::to_string(row.size()) + " fields for " +
                std::to_string(header.size()) + " columns");
}
std::string line_of(const std::vector<std::string>& fields) {
  std::string l;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) l += ',';
    l += field(fields[i]);
  }
  return l;
}
}  // namespace

bool begin_csv(const fs::path& file, bool append) {
  std::error_code ec;
  if (append || !fs::exists(file, ec)) return false;
  if (!fs::remove(file, ec) || ec) throw Error("cannot replace " + file.string() + ": " + ec.message());
  return true;
}

void write_csv(const fs::path& file, const std::vector<std::string>& header,
               const std::vector<std::vector<std::string>>& rows) {
  std::string text = line_of(header) + "\n";
  for (const auto& row : rows) {
    check_fields(file, header, row);
    text += line_of(row) + "\n";
  }
  write_file_atomically(file.string(), text, "result file");
}

std::string csv_line(const std::vector<std::string>& fields) { return line_of(fields); }

std::string csv_number(double v) { return mocap::text::format_double(v); }

void append_csv_row(const fs::path& file, const std::vector<std::string>& header, const std::vector<std::string>& row) {
  check_fields(file, header, row);
  std::error_code ec;
  if (file.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
    if (ec) throw Error("cannot create folder " + file.parent_path().string() + ": " + ec.message());
  }
  const std::string want = line_of(header);
  bool write_header = true;
  if (fs::exists(file, ec) && fs::file_size(file, ec) > 0) {
    std::ifstream in(file);
    std::string first;
    std::getline(in, first);
    if (!first.empty() && first.back() == '\r') first.pop_back();
    if (first != want)
      throw Error(file.string() + " has the header '" + first + "', expected '" + want +
                  "': move it away or choose another --out folder");
    write_header = false;
  }
  std::ofstream out(file, std::ios::app);
  if (!out) throw Error("cannot write " + file.string());
  if (write_header) out << want << "\n";
  out << line_of(row) << "\n";
  out.close();
  if (!out) throw Error("error while writing " + file.string());
}

}  // namespace tclvm::experiments
