// The certificate of a mesh file, decided by CGAL (a second implementation
// of structura's written-file certificate): for each file named on a line
// of standard input (OFF, OBJ or PLY, read by CGAL's own readers), one line
//
//   mesh closed outward self_intersecting
//
// of 0s and 1s: whether the polygons make a polygon mesh at all (each edge
// of at most two faces, in opposite directions, manifold vertices),
// CGAL::is_closed, Polygon_mesh_processing::is_outward_oriented and
// does_self_intersect, on the faces triangulated by triangulate_faces,
// all with the exact-constructions kernel. A file that
// cannot be read, or is not a mesh, is `0 0 0 0`. Nothing is repaired.

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <iostream>
#include <string>
#include <vector>

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

int main() {
  std::string path;
  while (std::getline(std::cin, path)) {
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> polygons;
    Mesh mesh;
    bool read = CGAL::IO::read_polygon_soup(path, points, polygons) && !polygons.empty();
    bool is_mesh = read && PMP::is_polygon_soup_a_polygon_mesh(polygons);
    if (!is_mesh) {
      std::cout << "0 0 0 0" << std::endl;
      continue;
    }
    PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
    // The orientation and intersection tests take triangles.
    bool triangulated = PMP::triangulate_faces(mesh);
    bool closed = CGAL::is_closed(mesh);
    bool outward = closed && triangulated && PMP::is_outward_oriented(mesh);
    bool intersecting = !triangulated || PMP::does_self_intersect(mesh);
    std::cout << "1 " << closed << " " << outward << " " << intersecting << std::endl;
  }
  return 0;
}
