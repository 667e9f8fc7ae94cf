// Cross-check of structura's per-plane arrangements against CGAL's
// Arrangement_2 over the exact kernel.
//
// Reads blocks from standard input: "plane n" followed by n segments
// "x1 y1 x2 y2" (exact rationals, "p" or "p/q"); for each block inserts
// the segments (CGAL computes every intersection) and prints
// "V E F": vertices, edges and faces (the unbounded face included).
// Build: g++ -std=c++17 -O1 arrangement_check.cpp -o arrangement_check -lgmp -lmpfr

#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <iostream>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using ET = K::Exact_kernel::FT;
using Traits = CGAL::Arr_segment_traits_2<K>;
using Arrangement = CGAL::Arrangement_2<Traits>;

static FT read_number(std::istream& in) {
  std::string text;
  in >> text;
  return FT(ET(text));
}

int main() {
  std::string word;
  std::size_t count;
  while (std::cin >> word >> count) {
    if (word != "plane") {
      std::cerr << "expected 'plane', found " << word << '\n';
      return 2;
    }
    std::vector<Traits::Curve_2> segments;
    for (std::size_t i = 0; i < count; ++i) {
      FT x1 = read_number(std::cin), y1 = read_number(std::cin), x2 = read_number(std::cin), y2 = read_number(std::cin);
      segments.emplace_back(K::Point_2(x1, y1), K::Point_2(x2, y2));
    }
    Arrangement arrangement;
    CGAL::insert(arrangement, segments.begin(), segments.end());
    std::cout << arrangement.number_of_vertices() << ' ' << arrangement.number_of_edges() << ' '
              << arrangement.number_of_faces() << '\n';
  }
  return 0;
}
