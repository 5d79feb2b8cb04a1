// Writes and reads the candidate CSV format, checking every field of every line.
#include "pushgrasp/candidates/candidate_csv.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/text.h"

namespace pushgrasp {
namespace {

// Shortest text that reads back as the very same double.
std::string Number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string Trim(const std::string& text) {
  const std::size_t begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r") - begin + 1);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  for (std::size_t comma; (comma = line.find(',', begin)) != std::string::npos; begin = comma + 1)
    fields.push_back(Trim(line.substr(begin, comma - begin)));
  fields.push_back(Trim(line.substr(begin)));
  return fields;
}

bool ValidId(const std::string& id) {
  if (id.empty()) return false;
  for (unsigned char c : id)
    if (!std::isalnum(c) && c != '_' && c != '.' && c != '-') return false;
  return true;
}

}  // namespace

void WriteCandidatesCsv(std::ostream& out, const std::vector<Candidate>& candidates) {
  out << kCandidateCsvHeader << "\n";
  for (const Candidate& c : candidates)
    out << c.id << ',' << Number(c.center.x()) << ',' << Number(c.center.y()) << ',' << Number(c.angle_deg)
        << ',' << Number(c.opening) << ',' << ToString(c.source) << "\n";
}

void WriteCandidatesCsv(const std::string& path, const std::vector<Candidate>& candidates) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  WriteCandidatesCsv(out, candidates);
  out.close();
  if (!out) throw InputError(path + ": cannot write the file");
}

std::vector<Candidate> ReadCandidatesCsv(std::istream& in, const std::string& name, double max_opening) {
  std::vector<Candidate> candidates;
  std::map<std::string, int> id_lines;
  std::string line;
  int number = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++number;
    // A UTF-8 byte-order mark, as Excel writes it, is not part of the header.
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    const std::string where = name + ":" + std::to_string(number) + ": ";
    if (Trim(line).empty()) continue;
    const std::vector<std::string> fields = SplitFields(line);
    if (!header_seen) {
      std::string header;
      for (std::size_t i = 0; i < fields.size(); ++i) header += (i ? "," : "") + fields[i];
      if (header != kCandidateCsvHeader)
        throw InputError(where + "expected the header '" + kCandidateCsvHeader + "', got '" + Trim(line) + "'");
      header_seen = true;
      continue;
    }
    if (fields.size() != 6)
      throw InputError(where + "expected 6 comma-separated columns (" + kCandidateCsvHeader + "), got " +
                       std::to_string(fields.size()));
    const auto fail = [&](const char* column, const std::string& what, const std::string& got) {
      throw InputError(where + "column '" + column + "': " + what + ", got '" + got + "'");
    };
    const auto read_number = [&](int index, const char* column, bool positive) {
      const std::string& text = fields[index];
      const std::string_view digits = !text.empty() && text[0] == '+' ? std::string_view(text).substr(1) : text;
      double value = 0;
      const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
      const bool ok = !digits.empty() && error == std::errc() && end == digits.data() + digits.size() &&
                      std::isfinite(value) && (!positive || value > 0);
      if (!ok) fail(column, positive ? "must be a finite number > 0" : "must be a finite number", text);
      return value;
    };

    Candidate c;
    c.id = fields[0];
    if (!ValidId(c.id)) fail("id", "must be non-empty letters, digits, '_', '.' or '-'", c.id);
    if (const auto [it, inserted] = id_lines.emplace(c.id, number); !inserted)
      fail("id", "repeats the id of line " + std::to_string(it->second), c.id);
    c.center.x() = read_number(1, "center_x", false);
    c.center.y() = read_number(2, "center_y", false);
    c.angle_deg = read_number(3, "angle_deg", false);
    c.opening = read_number(4, "opening", true);
    if (c.opening > max_opening)  // as evaluate checks grasp.opening
      fail("opening", "must be <= gripper.max_opening (" + Number(max_opening) + ")", fields[4]);
    const auto source = CandidateSourceFromString(fields[5]);
    if (!source) fail("source", "must be grid, hull_edge, diameter_min or user", fields[5]);
    c.source = *source;
    candidates.push_back(c);
  }
  if (!header_seen)
    throw InputError(name + ":1: expected the header '" + std::string(kCandidateCsvHeader) + "', got an empty file");
  return candidates;
}

std::vector<Candidate> ReadCandidatesCsv(const std::string& path, double max_opening) {
  // The path goes into JSON output (plan's candidates_from), which holds only UTF-8.
  if (!IsUtf8(path)) throw InputError("--candidates: the file's path is not UTF-8; rename the file");
  std::ifstream in(path);
  if (!std::filesystem::is_regular_file(path) || !in) throw InputError(path + ": cannot open file");
  return ReadCandidatesCsv(in, path, max_opening);
}

}  // namespace pushgrasp
