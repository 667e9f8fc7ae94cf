// Shared by arrangement_check.cpp and arrangement_faces.cpp: CGAL's exact
// kernel and arrangement types, and the input both read from standard
// input: blocks of "plane n" followed by n segments "x1 y1 x2 y2" (exact
// rationals, "p" or "p/q").
#pragma once

#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using ET = K::Exact_kernel::FT;
using Point = K::Point_2;
using Traits = CGAL::Arr_segment_traits_2<K>;
using Arrangement = CGAL::Arrangement_2<Traits>;

static FT read_number(std::istream& in) {
  std::string text;
  in >> text;
  return FT(ET(text));
}

// The arrangement of the next block's segments (CGAL computes every
// intersection); false at the end of the input. A block that does not
// start with "plane" ends the program with exit code 2.
static bool read_plane(std::istream& in, Arrangement& arrangement) {
  std::string word;
  std::size_t count;
  if (!(in >> word >> count)) return false;
  if (word != "plane") {
    std::cerr << "expected 'plane', found " << word << '\n';
    std::exit(2);
  }
  std::vector<Traits::Curve_2> segments;
  for (std::size_t i = 0; i < count; ++i) {
    FT x1 = read_number(in), y1 = read_number(in), x2 = read_number(in), y2 = read_number(in);
    segments.emplace_back(Point(x1, y1), Point(x2, y2));
  }
  arrangement.clear();
  CGAL::insert(arrangement, segments.begin(), segments.end());
  return true;
}
