// Joining chains into loops and flattening their curves to a chord tolerance.
#include "curves.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <unordered_map>

#include "pushgrasp/evaluator/error.h"

namespace pushgrasp::io {

std::string ReadWholeFile(const std::string& path) {
  // Only a regular file is opened (a FIFO would block the open), and at most 64 MiB of it is read.
  constexpr std::uintmax_t kMaxBytes = 64u << 20;
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) throw InputError(path + ": cannot open file (not a regular file)");
  if (const std::uintmax_t size = std::filesystem::file_size(path, error); !error && size > kMaxBytes)
    throw InputError(path + ": the file is larger than 64 MiB");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": cannot open file");
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

Curve Curve::Line(const Vec2& a, const Vec2& b) {
  Curve c;
  c.start = a;
  c.end = b;
  return c;
}

Curve Curve::Arc(const Vec2& center, const Vec2& u, const Vec2& v, double t0, double sweep) {
  Curve c;
  c.kind = Kind::kArc;
  c.center = center;
  c.u = u;
  c.v = v;
  c.t0 = t0;
  c.sweep = sweep;
  c.start = c.ArcPoint(t0);
  c.end = c.ArcPoint(t0 + sweep);
  return c;
}

void Curve::Reverse() {
  std::swap(start, end);
  if (kind == Kind::kCubic) std::swap(c1, c2);
  if (kind == Kind::kArc) {
    t0 += sweep;
    sweep = -sweep;
  }
}

void Transform(const Affine& map, Chain* chain) {
  for (Curve& c : chain->curves) {
    c.start = map(c.start);
    c.end = map(c.end);
    c.c1 = map(c.c1);
    c.c2 = map(c.c2);
    c.center = map(c.center);
    c.u = map.m * c.u;
    c.v = map.m * c.v;
  }
}

namespace {

// A segment count from its real-valued estimate: at least one, and at most 2^20 (reached only by
// curves millions of tolerances across, or non-finite estimates from absurd ones; no UB either way).
int Segments(double estimate) {
  constexpr double kMost = 1 << 20;
  return estimate >= 1 ? static_cast<int>(std::min(std::ceil(estimate), kMost)) : 1;
}

}  // namespace

void Flatten(const Curve& c, double tolerance, Polygon* out) {
  int n = 1;
  switch (c.kind) {
    case Curve::Kind::kLine: break;
    case Curve::Kind::kArc: {
      // The chord over a parameter step h strays at most a·(1 − cos(h/2)) from the arc, a the
      // largest semi-axis (exact for circles); at least one segment per quarter turn.
      const double uu = c.u.squaredNorm(), vv = c.v.squaredNorm(), uv = c.u.dot(c.v);
      const double a = std::sqrt(0.5 * (uu + vv + std::hypot(uu - vv, 2 * uv)));  // largest singular value of [u v]
      const double step = tolerance < a ? 2 * std::acos(1 - tolerance / a) : std::numbers::pi;
      n = Segments(std::abs(c.sweep) / std::min(step, std::numbers::pi / 2));
      for (int i = 1; i < n; ++i) out->push_back(c.ArcPoint(c.t0 + c.sweep * i / n));
      break;
    }
    case Curve::Kind::kQuadratic:
    case Curve::Kind::kCubic: {
      // A polyline through n + 1 evenly spaced parameters strays at most max|B''|/(8 n²) from the
      // curve; |B''| is bounded by the control polygon's second differences.
      const bool cubic = c.kind == Curve::Kind::kCubic;
      const Vec2 p0 = c.start, p1 = c.c1, p2 = cubic ? c.c2 : c.end, p3 = c.end;
      const double second = cubic ? 6 * std::max((p0 - 2 * p1 + p2).norm(), (p1 - 2 * p2 + p3).norm())
                                  : 2 * (p0 - 2 * p1 + p2).norm();
      n = Segments(std::sqrt(second / (8 * tolerance)));
      for (int i = 1; i < n; ++i) {
        const double t = static_cast<double>(i) / n, s = 1 - t;
        out->push_back(cubic ? Vec2(s * s * s * p0 + 3 * s * s * t * p1 + 3 * s * t * t * p2 + t * t * t * p3)
                             : Vec2(s * s * p0 + 2 * s * t * p1 + t * t * p2));
      }
      break;
    }
  }
  out->push_back(c.end);
}

std::string FileCoordinates::Point(const Vec2& p) const {
  std::ostringstream s;
  s << "(" << p.x() / from_file << ", " << p.y() / from_file << ")";
  return s.str();
}

std::string FileCoordinates::Length(double length) const {
  std::ostringstream s;
  s << length / from_file;
  return s.str();
}

namespace {

// The ends of the open chains, in a grid of cells as wide as the join tolerance: an end within the
// tolerance of a point lies in the point's cell or a neighbour. Each cell keeps its ends ordered by
// chain, so the first chain (in file order) that fits is found as a scan over all chains would.
class EndGrid {
 public:
  EndGrid(const std::vector<Chain>& open, double cell) : open_(open), cell_(cell) {
    for (std::size_t k = 0; k < open.size(); ++k) {
      cells_[Key(open[k].curves.front().start)].insert(2 * k);
      cells_[Key(open[k].curves.back().end)].insert(2 * k + 1);
    }
  }
  void Remove(std::size_t k) {
    cells_[Key(open_[k].curves.front().start)].erase(2 * k);
    cells_[Key(open_[k].curves.back().end)].erase(2 * k + 1);
  }
  // The first remaining chain with an end within `tolerance` of `p`, as 2·chain + (1 if it is the
  // chain's last end); its start wins over its end. Nothing: SIZE_MAX.
  std::size_t Find(const Vec2& p, double tolerance) const {
    std::size_t best = SIZE_MAX;
    const auto [x, y] = Key(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto found = cells_.find({x + dx, y + dy});
        if (found == cells_.end()) continue;
        for (std::size_t end : found->second) {
          if (end >= best) break;
          const Chain& chain = open_[end / 2];
          const Vec2& q = end % 2 ? chain.curves.back().end : chain.curves.front().start;
          if ((q - p).norm() <= tolerance) {
            best = end;
            break;
          }
        }
      }
    return best;
  }

 private:
  using Cell = std::pair<std::int64_t, std::int64_t>;
  struct CellHash {
    std::size_t operator()(const Cell& c) const {
      return std::hash<std::uint64_t>()(static_cast<std::uint64_t>(c.first) * 73856093u ^
                                        static_cast<std::uint64_t>(c.second) * 19349663u);
    }
  };
  Cell Key(const Vec2& p) const {
    // Clamped: far-off cells may share a key, which costs time, never a wrong join.
    const auto index = [&](double v) { return static_cast<std::int64_t>(std::clamp(std::floor(v / cell_), -1e18, 1e18)); };
    return {index(p.x()), index(p.y())};
  }
  const std::vector<Chain>& open_;
  double cell_;
  std::unordered_map<Cell, std::set<std::size_t>, CellHash> cells_;
};

// Joins the open chains end to end; each result is closed or throws. Of the chains that fit an end,
// the first in file order is taken (its start before its end).
std::vector<Chain> JoinOpenChains(const std::string& path, std::vector<Chain> open, double join_tolerance,
                                  const FileCoordinates& quote) {
  std::vector<Chain> loops;
  std::vector<bool> used(open.size(), false);
  EndGrid grid(open, join_tolerance);
  for (size_t first = 0; first < open.size(); ++first) {
    if (used[first]) continue;
    used[first] = true;
    grid.Remove(first);
    Chain loop = std::move(open[first]);
    const Vec2 start = loop.curves.front().start;
    while ((loop.curves.back().end - start).norm() > join_tolerance) {
      const Vec2 end = loop.curves.back().end;
      const std::size_t found = grid.Find(end, join_tolerance);
      if (found == SIZE_MAX) {
        // Name the gap: this end, and the nearest end of anything else that is not part of this chain.
        double nearest = (start - end).norm();
        Vec2 other = start;
        for (size_t k = 0; k < open.size(); ++k) {
          if (used[k]) continue;
          for (const Vec2& p : {open[k].curves.front().start, open[k].curves.back().end}) {
            if ((p - end).norm() < nearest) nearest = (p - end).norm(), other = p;
          }
        }
        std::ostringstream msg;
        msg << path << ": open outline: the chain of " << loop.curves.size() << " segment(s) starting with "
            << loop.origin << " at " << quote.Point(start) << " ends at " << quote.Point(end)
            << " with nothing there; the nearest end is " << quote.Point(other) << ", a gap of " << quote.Length(nearest)
            << " (ends join within " << quote.Length(join_tolerance) << "; in the file's unit: " << quote.unit
            << "); close the outline in CAD";
        throw InputError(msg.str());
      }
      const std::size_t next = found / 2;
      const bool reverse = found % 2 == 1;
      used[next] = true;
      grid.Remove(next);
      Chain& piece = open[next];
      if (reverse) {
        std::reverse(piece.curves.begin(), piece.curves.end());
        for (Curve& c : piece.curves) c.Reverse();
      }
      piece.curves.front().start = end;  // within the tolerance: make it exact
      loop.curves.insert(loop.curves.end(), piece.curves.begin(), piece.curves.end());
    }
    loop.curves.back().end = start;
    loop.closed = true;
    loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace

std::vector<Polygon> AssembleLoops(const std::string& path, std::vector<Chain> chains, double tolerance,
                                   double join_tolerance, const FileCoordinates& quote, Flattened* report) {
  std::vector<Chain> closed, open;
  for (Chain& chain : chains) {
    if (chain.curves.empty()) continue;
    // A chain whose ends meet closes by itself, whatever the file says.
    const bool ends_meet = (chain.curves.back().end - chain.curves.front().start).norm() <= join_tolerance;
    (chain.closed || ends_meet ? closed : open).push_back(std::move(chain));
  }
  for (Chain& loop : JoinOpenChains(path, std::move(open), join_tolerance, quote)) closed.push_back(std::move(loop));

  std::vector<Polygon> loops;
  for (const Chain& chain : closed) {
    if (chain.repeated_closing) report->notes.push_back(chain.origin + ": the last vertex repeats the first; dropped it");
    Polygon loop{chain.curves.front().start};
    for (const Curve& c : chain.curves) {
      const size_t before = loop.size();
      Flatten(c, tolerance, &loop);
      if (c.kind != Curve::Kind::kLine) {
        ++report->curves;
        report->curve_vertices += static_cast<int>(loop.size() - before);
      }
    }
    // The end is back at the start (a closed chain), and zero-length segments add nothing.
    loop.erase(std::unique(loop.begin(), loop.end()), loop.end());
    if (loop.size() > 1 && (loop.back() - loop.front()).norm() <= join_tolerance) loop.pop_back();
    loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace pushgrasp::io
