// geometry plugin, the one CGAL translation unit: the union of ribs with a sweep
// (PMP::corefine_and_compute_union, regions carried by a visitor), the surface check (open
// boundary, non-manifold edges, self-intersections, degenerate triangles, each with a location)
// and the import of a user's STL/OBJ/PLY file (weld, soup repair, orientation, stitching, or a
// refusal naming what is wrong and where).  Everything is behind extern "C" (geometry.h); every
// exception is caught here.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <new>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "geometry.h"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point;
typedef CGAL::Surface_mesh<Point> Mesh;
typedef Mesh::Vertex_index V;
typedef Mesh::Face_index F;
typedef Mesh::Halfedge_index H;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Failure {
  int status;
  std::string what;
};

void silent_warning(const char *, const char *, const char *, int, const char *) {}
// The library never prints: CGAL's warnings go to std::cerr by default (process-wide, once).
void quiet_cgal() {
  static const bool once = (CGAL::set_warning_handler(silent_warning), true);
  (void)once;
}

int caught(char *msg, size_t len) {
  try {
    throw;
  } catch (const Failure &f) {
    std::snprintf(msg, len, "%s", f.what.c_str());
    return f.status;
  } catch (const std::bad_alloc &) {
    std::snprintf(msg, len, "out of memory in CGAL");
    return REMESH_ERR_MEMORY;
  } catch (const std::exception &e) {
    std::snprintf(msg, len, "CGAL failed: %s", e.what());
    return REMESH_ERR_MESH;
  } catch (...) {
    std::snprintf(msg, len, "CGAL failed: unknown exception");
    return REMESH_ERR_MESH;
  }
}

std::string where(const double p[3]) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.6g, %.6g, %.6g) m", p[0], p[1], p[2]);
  return b;
}

typedef std::vector<std::vector<std::size_t>> Polygons;

// The checks of geometry.h on a triangle soup (every polygon a triangle).
void check_soup(const std::vector<Point> &pts, const Polygons &tris, GeoCheck *chk) {
  std::memset(chk, 0, sizeof *chk);
  chk->self_tri[0] = chk->self_tri[1] = -1;
  std::map<std::pair<std::size_t, std::size_t>, int> count;
  for (const auto &t : tris)
    for (int k = 0; k < 3; k++) {
      std::size_t a = t[k], b = t[(k + 1) % 3];
      count[std::make_pair(std::min(a, b), std::max(a, b))]++;
    }
  for (const auto &ec : count) {
    const Point &p = pts[ec.first.first], &q = pts[ec.first.second];
    double mid[3] = {0.5 * (p.x() + q.x()), 0.5 * (p.y() + q.y()), 0.5 * (p.z() + q.z())};
    if (ec.second == 1) {
      if (chk->nborder_edges == 0)
        std::memcpy(chk->border_where, mid, sizeof mid);
      chk->nborder_edges++;
      chk->border_length += std::sqrt(CGAL::squared_distance(p, q));
    } else if (ec.second > 2) {
      if (chk->nnonmanifold == 0)
        std::memcpy(chk->nonmanifold_where, mid, sizeof mid);
      chk->nnonmanifold++;
    }
  }
  for (std::size_t i = 0; i < tris.size(); i++) {
    const Point &a = pts[tris[i][0]], &b = pts[tris[i][1]], &c = pts[tris[i][2]];
    if (CGAL::collinear(a, b, c)) {
      if (chk->ndegenerate == 0) {
        Point g = CGAL::centroid(a, b, c);
        chk->degenerate_where[0] = g.x();
        chk->degenerate_where[1] = g.y();
        chk->degenerate_where[2] = g.z();
      }
      chk->ndegenerate++;
    }
  }
  if (chk->nnonmanifold > 0)
    return;  // no halfedge structure to search for intersections
  std::vector<Point> opts(pts);
  Polygons otris(tris);
  if (!PMP::is_polygon_soup_a_polygon_mesh(otris) && !PMP::orient_polygon_soup(opts, otris)) {
    // every edge has at most two triangles, so a vertex is pinched (two fans meet there: the
    // orientation duplicated it at the end of the points) or the surface is not orientable
    chk->nnonmanifold = 1;
    const Point &p = opts.size() > pts.size() ? opts.back() : opts.front();
    chk->nonmanifold_where[0] = p.x();
    chk->nonmanifold_where[1] = p.y();
    chk->nonmanifold_where[2] = p.z();
    return;
  }
  Mesh m;
  PMP::polygon_soup_to_polygon_mesh(opts, otris, m);
  if (chk->nborder_edges > 0) {
    std::vector<H> cycles;
    PMP::extract_boundary_cycles(m, std::back_inserter(cycles));
    chk->nborder_loops = static_cast<int64_t>(cycles.size());
    if (!cycles.empty()) {  // the first loop's centroid says where the hole is
      double c[3] = {0, 0, 0};
      int n = 0;
      for (H h : CGAL::halfedges_around_face(cycles.front(), m)) {
        const Point &p = m.point(m.source(h));
        c[0] += p.x();
        c[1] += p.y();
        c[2] += p.z();
        n++;
      }
      for (int k = 0; k < 3; k++)
        chk->border_where[k] = c[k] / n;
    }
  }
  if (chk->ndegenerate > 0)
    return;  // a zero-area triangle makes the intersection test meaningless
  std::vector<std::pair<F, F>> pairs;
  PMP::self_intersections(m, std::back_inserter(pairs));
  chk->nself = static_cast<int64_t>(pairs.size());
  if (!pairs.empty()) {
    // faces were added in soup order, so their index is the triangle's
    std::pair<F, F> first = *std::min_element(pairs.begin(), pairs.end());
    chk->self_tri[0] = static_cast<int64_t>(first.first.idx());
    chk->self_tri[1] = static_cast<int64_t>(first.second.idx());
    double c[3] = {0, 0, 0};
    for (V v : CGAL::vertices_around_face(m.halfedge(first.first), m)) {
      c[0] += m.point(v).x() / 3;
      c[1] += m.point(v).y() / 3;
      c[2] += m.point(v).z() / 3;
    }
    std::memcpy(chk->self_where, c, sizeof c);
  }
}

void soup_of(const RemeshSurf *s, std::vector<Point> &pts, Polygons &tris) {
  pts.clear();
  tris.clear();
  for (int64_t i = 0; i < s->nv; i++)
    pts.emplace_back(s->xyz[3 * i], s->xyz[3 * i + 1], s->xyz[3 * i + 2]);
  for (int64_t t = 0; t < s->nt; t++) {
    std::vector<std::size_t> f(3);
    for (int k = 0; k < 3; k++) {
      int64_t v = s->tris[3 * t + k];
      if (v < 0 || v >= s->nv)
        throw Failure{REMESH_ERR_MESH, "triangle " + std::to_string(t) + " has node " +
                                           std::to_string(v) + " out of range"};
      f[k] = static_cast<std::size_t>(v);
    }
    tris.push_back(f);
  }
}

// The surface as a Surface_mesh with its regions in the face property "f:region".
void to_mesh(const RemeshSurf *s, Mesh &m) {
  for (int64_t i = 0; i < s->nv; i++)
    m.add_vertex(Point(s->xyz[3 * i], s->xyz[3 * i + 1], s->xyz[3 * i + 2]));
  auto reg = m.add_property_map<F, int>("f:region", -1).first;
  for (int64_t t = 0; t < s->nt; t++) {
    const int64_t *c = s->tris + 3 * t;
    F f = m.add_face(V((Mesh::size_type)c[0]), V((Mesh::size_type)c[1]), V((Mesh::size_type)c[2]));
    if (f == Mesh::null_face())
      throw Failure{REMESH_ERR_MESH,
                    "triangle " + std::to_string(t) + " makes the surface non-manifold"};
    reg[f] = s->region ? s->region[t] : 0;
  }
}

// A compact copy of m (garbage collected) into out; regions from "f:region".
void from_mesh(Mesh &m, RemeshSurf *out) {
  m.collect_garbage();
  auto reg = m.property_map<F, int>("f:region").first;
  out->nv = static_cast<int64_t>(m.number_of_vertices());
  out->nt = static_cast<int64_t>(m.number_of_faces());
  out->xyz = static_cast<double *>(std::malloc(sizeof(double) * 3 * (size_t)out->nv + 1));
  out->tris = static_cast<int64_t *>(std::malloc(sizeof(int64_t) * 3 * (size_t)out->nt + 1));
  out->region = static_cast<int32_t *>(std::malloc(sizeof(int32_t) * (size_t)out->nt + 1));
  if (!out->xyz || !out->tris || !out->region)
    throw std::bad_alloc();
  for (V v : m.vertices()) {
    const Point &p = m.point(v);
    out->xyz[3 * v.idx()] = p.x();
    out->xyz[3 * v.idx() + 1] = p.y();
    out->xyz[3 * v.idx() + 2] = p.z();
  }
  int64_t t = 0;
  for (F f : m.faces()) {
    int k = 0;
    for (V v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      if (k == 3)
        throw Failure{REMESH_ERR_MESH, "a face with more than three vertices"};
      out->tris[3 * t + k++] = static_cast<int64_t>(v.idx());
    }
    out->region[t] = reg[f];
    t++;
  }
}

// Regions through the corefinement: a split face's pieces and a copied face keep the region.
struct Region_visitor : public PMP::Corefinement::Default_visitor<Mesh> {
  int *current;
  static Mesh::Property_map<F, int> map_of(const Mesh &m) {
    return m.property_map<F, int>("f:region").first;
  }
  void before_subface_creations(F f, Mesh &tm) { *current = map_of(tm)[f]; }
  void after_subface_created(F f, Mesh &tm) { map_of(tm)[f] = *current; }
  void after_face_copy(F src, const Mesh &tsrc, F tgt, Mesh &ttgt) {
    map_of(ttgt)[tgt] = map_of(tsrc)[src];
  }
};

// Weld points closer than tol (sweep along x); returns how many were merged.
int64_t weld_points(std::vector<Point> &pts, Polygons &polys, double tol) {
  const std::size_t n = pts.size();
  std::vector<std::size_t> order(n), rep(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (pts[a].x() != pts[b].x())
      return pts[a].x() < pts[b].x();
    if (pts[a].y() != pts[b].y())
      return pts[a].y() < pts[b].y();
    if (pts[a].z() != pts[b].z())
      return pts[a].z() < pts[b].z();
    return a < b;
  });
  std::iota(rep.begin(), rep.end(), 0);
  const double tol2 = tol * tol;
  int64_t merged = 0;
  std::vector<std::size_t> leaders;  // leaders within tol in x of the current point
  std::size_t lo = 0;
  for (std::size_t k = 0; k < n; k++) {
    std::size_t i = order[k];
    while (lo < leaders.size() && pts[leaders[lo]].x() < pts[i].x() - tol)
      lo++;
    bool found = false;
    for (std::size_t j = lo; j < leaders.size(); j++)
      if (CGAL::squared_distance(pts[leaders[j]], pts[i]) <= tol2) {
        rep[i] = leaders[j];
        merged++;
        found = true;
        break;
      }
    if (!found)
      leaders.push_back(i);
  }
  for (auto &p : polys)
    for (auto &v : p)
      v = rep[v];
  return merged;
}

std::string describe(const GeoCheck &c) {
  char b[512];
  if (c.nnonmanifold > 0) {
    std::snprintf(b, sizeof b,
                  "the surface is not manifold: %lld edge(s) shared by more than two faces or a "
                  "vertex where two sheets touch, the first near %s",
                  (long long)c.nnonmanifold, where(c.nonmanifold_where).c_str());
  } else if (c.nborder_edges > 0) {
    std::snprintf(b, sizeof b,
                  "the surface is open: %lld boundary loop(s) of %lld edges, total length %.6g "
                  "m, the first around %s (a missing face or a gap wider than the weld "
                  "distance)",
                  (long long)c.nborder_loops, (long long)c.nborder_edges, c.border_length,
                  where(c.border_where).c_str());
  } else if (c.ndegenerate > 0) {
    std::snprintf(b, sizeof b, "the surface has %lld zero-area triangle(s), the first at %s",
                  (long long)c.ndegenerate, where(c.degenerate_where).c_str());
  } else if (c.nself > 0) {
    std::snprintf(b, sizeof b,
                  "the surface intersects itself: %lld pair(s) of triangles, the first "
                  "(triangles %lld and %lld) near %s",
                  (long long)c.nself, (long long)c.self_tri[0], (long long)c.self_tri[1],
                  where(c.self_where).c_str());
  } else {
    b[0] = 0;
  }
  return b;
}

}  // namespace

extern "C" int geo_cgal_check(const RemeshSurf *s, GeoCheck *chk, char *msg, size_t len) {
  quiet_cgal();
  try {
    if (!s || s->nt < 4)
      throw Failure{REMESH_ERR_MESH, "the surface has fewer than 4 triangles"};
    std::vector<Point> pts;
    Polygons tris;
    soup_of(s, pts, tris);
    check_soup(pts, tris, chk);
    msg[0] = 0;
    return REMESH_OK;
  } catch (...) {
    return caught(msg, len);
  }
}

extern "C" int geo_cgal_union(const RemeshSurf *a, const RemeshSurf *b, RemeshSurf *out,
                              char *msg, size_t len) {
  quiet_cgal();
  std::memset(out, 0, sizeof *out);
  try {
    Mesh ma, mb;
    to_mesh(a, ma);
    to_mesh(b, mb);
    int current = -1;
    Region_visitor vis;
    vis.current = &current;
    if (!PMP::corefine_and_compute_union(ma, mb, ma, CGAL::parameters::visitor(vis),
                                         CGAL::parameters::default_values(),
                                         CGAL::parameters::default_values()))
      throw Failure{REMESH_ERR_MESH, "the corefinement could not unite the ribs with the sweep "
                                     "(their union is not a manifold solid)"};
    from_mesh(ma, out);
    for (int64_t t = 0; t < out->nt; t++)
      if (out->region[t] < 0)
        throw Failure{REMESH_ERR_MESH, "the union lost the region of a face"};
    msg[0] = 0;
    return REMESH_OK;
  } catch (...) {
    remesh_surf_free(out);
    return caught(msg, len);
  }
}

extern "C" int geo_cgal_read(const char *path, double scale, double weld, RemeshSurf *out,
                             GeoImportReport *rep, char *msg, size_t len) {
  quiet_cgal();
  std::memset(out, 0, sizeof *out);
  std::memset(rep, 0, sizeof *rep);
  try {
    std::vector<Point> pts;
    Polygons polys;
    if (!CGAL::IO::read_polygon_soup(std::string(path), pts, polys))
      throw Failure{REMESH_ERR_ARGUMENT,
                    std::string("cannot read '") + path +
                        "' as STL (ASCII or binary), OBJ, PLY or OFF (missing, unreadable, "
                        "or an extension other than .stl .obj .ply .off)"};
    rep->npoints_in = static_cast<int64_t>(pts.size());
    rep->npolygons_in = static_cast<int64_t>(polys.size());
    if (polys.size() < 4)
      throw Failure{REMESH_ERR_MESH, std::string("'") + path + "' has " +
                                         std::to_string(polys.size()) +
                                         " faces: a closed surface needs at least 4"};
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (auto &p : pts) {
      p = Point(p.x() * scale, p.y() * scale, p.z() * scale);
      const double c[3] = {p.x(), p.y(), p.z()};
      for (int k = 0; k < 3; k++) {
        if (!std::isfinite(c[k]))
          throw Failure{REMESH_ERR_MESH, std::string("'") + path + "' has a non-finite coordinate"};
        lo[k] = std::min(lo[k], c[k]);
        hi[k] = std::max(hi[k], c[k]);
      }
    }
    for (const auto &p : polys)
      for (std::size_t v : p)
        if (v >= pts.size())
          throw Failure{REMESH_ERR_MESH, std::string("'") + path + "' has a face with a vertex "
                                                                   "index out of range"};
    double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                            (hi[2] - lo[2]) * (hi[2] - lo[2]));
    rep->weld = weld > 0 ? weld : 1e-6 * diag;
    rep->nwelded = weld_points(pts, polys, rep->weld);
    const std::size_t before = polys.size();
    PMP::repair_polygon_soup(pts, polys);
    rep->nremoved = static_cast<int64_t>(before) - static_cast<int64_t>(polys.size());
    // triangulate what is left (OBJ and PLY may hold quads) through a mesh when possible
    std::vector<Point> tp = pts;
    Polygons tris;
    for (const auto &p : polys) {
      if (p.size() == 3) {
        tris.push_back(p);
        continue;
      }
      for (std::size_t k = 1; k + 1 < p.size(); k++)  // a fan: faces of a tool file are convex
        tris.push_back({p[0], p[k], p[k + 1]});
    }
    GeoCheck chk;
    check_soup(tp, tris, &chk);
    if (chk.nnonmanifold > 0 || chk.nborder_edges > 0 || chk.ndegenerate > 0 || chk.nself > 0)
      throw Failure{REMESH_ERR_MESH, std::string("'") + path + "': " + describe(chk)};
    if (!PMP::orient_polygon_soup(tp, tris))
      throw Failure{REMESH_ERR_MESH, std::string("'") + path + "': the faces cannot be oriented "
                                                               "consistently (a non-orientable "
                                                               "or pinched surface)"};
    Mesh m;
    PMP::polygon_soup_to_polygon_mesh(tp, tris, m);
    rep->nstitched = static_cast<int64_t>(PMP::stitch_borders(m));
    if (!CGAL::is_closed(m))
      throw Failure{REMESH_ERR_MESH, std::string("'") + path + "': the surface is open after "
                                                               "stitching"};
    if (!PMP::is_outward_oriented(m)) {
      PMP::reverse_face_orientations(m);
      rep->reversed = 1;
    }
    m.add_property_map<F, int>("f:region", 0);
    from_mesh(m, out);
    msg[0] = 0;
    return REMESH_OK;
  } catch (...) {
    remesh_surf_free(out);
    return caught(msg, len);
  }
}
