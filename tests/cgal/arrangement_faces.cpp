// Cross-check of the faces of structura's per-plane arrangements against
// CGAL's Arrangement_2 over the exact kernel.
//
// Reads blocks from standard input: "plane n" followed by n segments
// "x1 y1 x2 y2" (exact rationals, "p" or "p/q"); for each block inserts the
// segments (CGAL computes every intersection) and prints "faces k" and then
// each bounded face on a line, in canonical form:
//   outer ring, then " | " and each hole ring, holes sorted as text;
// a ring is its vertices "x y" with repeated and collinear ones dropped
// (straight-through vertices and the tips of dangling edges), rings left
// with fewer than three vertices dropped, outer rings counter-clockwise and
// holes clockwise, starting at the lexicographically smallest vertex.
// structura's candidates are put in the same form by tests/cgal.rs.
// Build: g++ -std=c++17 -O1 arrangement_faces.cpp -o arrangement_faces -lgmp -lmpfr

#include "plane_blocks.h"

#include <CGAL/Fraction_traits.h>

#include <algorithm>
#include <sstream>

static std::string text_of(const FT& x) {
  ET e = CGAL::exact(x);
  CGAL::Fraction_traits<ET>::Numerator_type num;
  CGAL::Fraction_traits<ET>::Denominator_type den;
  CGAL::Fraction_traits<ET>::Decompose()(e, num, den);
  std::ostringstream out;
  out << num;
  if (den != 1) out << '/' << den;
  return out.str();
}

// The canonical text of a ring, or "" when it has fewer than three vertices
// left; `outer` asks for counter-clockwise.
static std::string canonical(std::vector<Point> ring, bool outer) {
  bool changed = true;
  while (changed && ring.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Point& a = ring[(i + ring.size() - 1) % ring.size()];
      const Point& b = ring[i];
      const Point& c = ring[(i + 1) % ring.size()];
      if (a == b || CGAL::orientation(a, b, c) == CGAL::COLLINEAR) {
        ring.erase(ring.begin() + i);
        changed = true;
        break;
      }
    }
  }
  if (ring.size() < 3) return "";
  FT area = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Point& p = ring[i];
    const Point& q = ring[(i + 1) % ring.size()];
    area += p.x() * q.y() - q.x() * p.y();
  }
  if ((area > 0) != outer) std::reverse(ring.begin(), ring.end());
  auto first = std::min_element(ring.begin(), ring.end(), [](const Point& a, const Point& b) {
    return CGAL::compare_xy(a, b) == CGAL::SMALLER;
  });
  std::rotate(ring.begin(), first, ring.end());
  std::string out;
  for (const Point& p : ring) {
    if (!out.empty()) out += ' ';
    out += text_of(p.x()) + ' ' + text_of(p.y());
  }
  return out;
}

static std::vector<Point> ring_of(Arrangement::Ccb_halfedge_const_circulator start) {
  std::vector<Point> ring;
  auto edge = start;
  do {
    ring.push_back(edge->source()->point());
  } while (++edge != start);
  return ring;
}

int main() {
  Arrangement arrangement;
  while (read_plane(std::cin, arrangement)) {
    std::vector<std::string> faces;
    for (auto f = arrangement.faces_begin(); f != arrangement.faces_end(); ++f) {
      if (f->is_unbounded()) continue;
      std::string outer = canonical(ring_of(f->outer_ccb()), true);
      if (outer.empty()) continue;
      std::vector<std::string> holes;
      for (auto h = f->inner_ccbs_begin(); h != f->inner_ccbs_end(); ++h) {
        std::string hole = canonical(ring_of(*h), false);
        if (!hole.empty()) holes.push_back(hole);
      }
      std::sort(holes.begin(), holes.end());
      for (const std::string& hole : holes) outer += " | " + hole;
      faces.push_back(outer);
    }
    std::sort(faces.begin(), faces.end());
    std::cout << "faces " << faces.size() << '\n';
    for (const std::string& face : faces) std::cout << face << '\n';
  }
  return 0;
}
