// Cross-check of structura's per-plane arrangements against CGAL's
// Arrangement_2 over the exact kernel.
//
// Reads blocks from standard input: "plane n" followed by n segments
// "x1 y1 x2 y2" (exact rationals, "p" or "p/q"); for each block inserts
// the segments (CGAL computes every intersection) and prints
// "V E F": vertices, edges and faces (the unbounded face included).
// Build: g++ -std=c++17 -O1 arrangement_check.cpp -o arrangement_check -lgmp -lmpfr

#include "plane_blocks.h"

int main() {
  Arrangement arrangement;
  while (read_plane(std::cin, arrangement)) {
    std::cout << arrangement.number_of_vertices() << ' ' << arrangement.number_of_edges() << ' '
              << arrangement.number_of_faces() << '\n';
  }
  return 0;
}
