// Cross-check of structura's exact kernel against CGAL's
// Exact_predicates_exact_constructions_kernel.
//
// Reads commands from standard input, one per line, numbers as exact
// rationals in decimal ("p" or "p/q"):
//   plane a b c d        defines plane number i (counting from 0): a x + b y + c z + d = 0
//   triple i j k         prints "point x y z" (exact) or "none"
//   side i x y z         prints "side s" with s in -1, 0, 1
// Build: g++ -std=c++17 -O1 kernel_check.cpp -o kernel_check -lgmp -lmpfr

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using ET = K::Exact_kernel::FT;

static FT read_number(std::istream& in) {
  std::string text;
  in >> text;
  return FT(ET(text));
}

static std::string text(const FT& x) {
  std::ostringstream out;
  out << CGAL::exact(x);
  return out.str();
}

template <class Result>
static const K::Point_3* as_point(const Result& result) {
#if CGAL_VERSION_NR >= 1060000000
  return std::get_if<K::Point_3>(&*result);
#else
  return boost::get<K::Point_3>(&*result);
#endif
}

int main() {
  std::vector<K::Plane_3> planes;
  std::string command;
  while (std::cin >> command) {
    if (command == "plane") {
      FT a = read_number(std::cin), b = read_number(std::cin), c = read_number(std::cin), d = read_number(std::cin);
      planes.emplace_back(a, b, c, d);
    } else if (command == "triple") {
      std::size_t i, j, k;
      std::cin >> i >> j >> k;
      auto result = CGAL::intersection(planes.at(i), planes.at(j), planes.at(k));
      const K::Point_3* p = result ? as_point(result) : nullptr;
      if (p) {
        std::cout << "point " << text(p->x()) << ' ' << text(p->y()) << ' ' << text(p->z()) << '\n';
      } else {
        std::cout << "none\n";
      }
    } else if (command == "side") {
      std::size_t i;
      std::cin >> i;
      FT x = read_number(std::cin), y = read_number(std::cin), z = read_number(std::cin);
      CGAL::Oriented_side side = planes.at(i).oriented_side(K::Point_3(x, y, z));
      std::cout << "side " << (side == CGAL::ON_POSITIVE_SIDE ? 1 : side == CGAL::ON_NEGATIVE_SIDE ? -1 : 0) << '\n';
    } else {
      std::cerr << "unknown command " << command << '\n';
      return 2;
    }
  }
  return 0;
}
