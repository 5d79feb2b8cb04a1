// Candidate lists as CSV files, so that users can hand-edit them or supply their own.
//
// The first line is exactly `id,center_x,center_y,angle_deg,opening,source`; then one candidate per
// line. Numbers are written in their shortest exact form, so a written list reads back bit-identical.
// Reading accepts blank lines and spaces around fields, not quoting: an id is letters, digits and
// `_ . -`; numbers must be finite, opening > 0; source is grid, hull_edge, diameter_min or user. Every
// error is an InputError naming the file, the line and the column.
#pragma once

#include <iosfwd>
#include <cmath>
#include <string>
#include <vector>

#include "pushgrasp/candidates/candidate.h"

namespace pushgrasp {

inline constexpr const char* kCandidateCsvHeader = "id,center_x,center_y,angle_deg,opening,source";

void WriteCandidatesCsv(std::ostream& out, const std::vector<Candidate>& candidates);
// Throws InputError if the file cannot be written.
void WriteCandidatesCsv(const std::string& path, const std::vector<Candidate>& candidates);

// `name` is the file name used in messages. Rejects duplicate ids (naming both lines) and, like a
// grasp, an opening above `max_opening` (gripper.max_opening; naming the line and the bound).
std::vector<Candidate> ReadCandidatesCsv(std::istream& in, const std::string& name,
                                         double max_opening = INFINITY);
std::vector<Candidate> ReadCandidatesCsv(const std::string& path, double max_opening = INFINITY);

}  // namespace pushgrasp
