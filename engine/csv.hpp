#pragma once
// RFC 4180 CSV: the one reader/writer for every table the engine writes and reads back (resume, merge, regress).
#include <string>
#include <vector>

namespace engine {

std::string csv_escape(const std::string& field);
std::string csv_line(const std::vector<std::string>& fields);  // with trailing '\n'
// Parses a whole CSV text into rows. A last line without its '\n' is reported through `incomplete_tail`
// (set to the byte offset where it starts, or npos) and not returned: a killed writer leaves such a line.
std::vector<std::vector<std::string>> csv_parse(const std::string& text, std::size_t* incomplete_tail = nullptr);
std::string read_file(const std::string& path);  // throws std::runtime_error when unreadable
// Writes via a temporary file and rename, so readers never see a half-written file.
void write_file_atomic(const std::string& path, const std::string& content);

// A CSV table in memory with named columns.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const;  // -1 when absent
  std::string to_csv() const;
  static Table parse(const std::string& text);
  static Table load(const std::string& path);
};

}  // namespace engine
