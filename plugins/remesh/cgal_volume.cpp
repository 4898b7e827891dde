// remesh plugin, CGAL translation unit 2 of 2: the volume.  Mesh_3 tetrahedralisation of a
// closed surface with its sharp edges and region boundaries protected as polylines; the
// sequential mesher with a seeded random generator, so the same input gives the same mesh.
// The facet and cell sizes are scalars, or a field graded with the distance from the feature
// curves (fine only near small features such as a sweep's ribs).
// Everything is behind extern "C" (remesh.h); every exception is caught here.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "remesh.h"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point;
typedef CGAL::Surface_mesh<Point> Mesh;
typedef Mesh::Vertex_index V;
typedef Mesh::Face_index F;
typedef Mesh::Halfedge_index H;
typedef CGAL::Polyhedral_mesh_domain_with_features_3<K, Mesh> Domain;
typedef CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type Tr;
typedef CGAL::Mesh_complex_3_in_triangulation_3<Tr, Domain::Corner_index, Domain::Curve_index>
    C3t3;
typedef CGAL::Mesh_criteria_3<Tr> Criteria;
typedef CGAL::AABB_face_graph_triangle_primitive<Mesh> Primitive;
typedef CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>> Tree;
typedef K::Segment_3 Segment;
typedef CGAL::AABB_segment_primitive<K, std::vector<Segment>::const_iterator> Segment_primitive;
typedef CGAL::AABB_tree<CGAL::AABB_traits<K, Segment_primitive>> Segment_tree;
namespace params = CGAL::parameters;

struct Failure {
  int status;
  std::string what;
};

const double kPi = 3.14159265358979323846;

// Unit normal of a triangle; false when it is nearly flat (height < 1e-6 of its longest edge).
bool unit_normal(const double *x, const int64_t *t, double n[3]) {
  const double *a = x + 3 * t[0], *b = x + 3 * t[1], *c = x + 3 * t[2];
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  n[0] = u[1] * v[2] - u[2] * v[1];
  n[1] = u[2] * v[0] - u[0] * v[2];
  n[2] = u[0] * v[1] - u[1] * v[0];
  double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  double w[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
  double l2 = std::max({u[0] * u[0] + u[1] * u[1] + u[2] * u[2],
                        v[0] * v[0] + v[1] * v[1] + v[2] * v[2],
                        w[0] * w[0] + w[1] * w[1] + w[2] * w[2]});
  if (l > 0)
    for (int k = 0; k < 3; k++)
      n[k] /= l;
  return l > 1e-6 * l2;
}

// Feature edges (sharp or between regions) chained into polylines that meet only at their ends:
// corners are feature vertices of degree != 2 and those where the curve turns by more than
// corner_deg (so a faceted rim keeps its vertices instead of being cut by chords).  Closed loops
// repeat their first point.
std::vector<std::vector<Point>> feature_polylines(const RemeshSurf *in, double angle_deg,
                                                  double corner_deg) {
  const int64_t nt = in->nt;
  std::map<std::pair<int64_t, int64_t>, std::pair<int64_t, int64_t>> edge_faces;
  for (int64_t t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      int64_t a = in->tris[3 * t + k], b = in->tris[3 * t + (k + 1) % 3];
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = edge_faces.find(key);
      if (it == edge_faces.end())
        edge_faces.emplace(key, std::make_pair(t, int64_t(-1)));
      else
        it->second.second = t;
    }
  const double cos_lim = std::cos(angle_deg * kPi / 180);
  const double cos_corner = std::cos(corner_deg * kPi / 180);
  std::vector<std::pair<int64_t, int64_t>> fe;
  for (const auto &ef : edge_faces) {
    int64_t f0 = ef.second.first, f1 = ef.second.second;
    if (f1 < 0)
      throw Failure{REMESH_ERR_MESH, "the surface is not closed"};
    bool feat = in->region && in->region[f0] != in->region[f1];
    if (!feat) {
      double n0[3], n1[3];
      // a nearly flat triangle's normal is noise: it makes no sharp edge
      if (unit_normal(in->xyz, in->tris + 3 * f0, n0) && unit_normal(in->xyz, in->tris + 3 * f1, n1))
        feat = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2] < cos_lim;
    }
    if (feat)
      fe.push_back(ef.first);
  }
  std::map<int64_t, std::vector<size_t>> adj;  // vertex -> incident feature edges
  for (size_t i = 0; i < fe.size(); i++) {
    adj[fe[i].first].push_back(i);
    adj[fe[i].second].push_back(i);
  }
  auto other = [&](size_t e, int64_t v) { return fe[e].first == v ? fe[e].second : fe[e].first; };
  std::map<int64_t, bool> corner;
  for (const auto &va : adj) {
    bool c = va.second.size() != 2;
    if (!c) {
      const double *p = in->xyz + 3 * va.first;
      const double *a = in->xyz + 3 * other(va.second[0], va.first);
      const double *b = in->xyz + 3 * other(va.second[1], va.first);
      double u[3], w[3], lu = 0, lw = 0, d = 0;
      for (int k = 0; k < 3; k++) {
        u[k] = p[k] - a[k];
        w[k] = b[k] - p[k];
        lu += u[k] * u[k];
        lw += w[k] * w[k];
        d += u[k] * w[k];
      }
      c = d < cos_corner * std::sqrt(lu * lw);
    }
    corner[va.first] = c;
  }
  auto pt = [&](int64_t v) {
    return Point(in->xyz[3 * v], in->xyz[3 * v + 1], in->xyz[3 * v + 2]);
  };
  std::vector<char> used(fe.size(), 0);
  std::vector<std::vector<Point>> lines;
  auto walk = [&](int64_t start, size_t e) {
    std::vector<Point> line{pt(start)};
    int64_t v = start;
    for (;;) {
      used[e] = 1;
      v = other(e, v);
      line.push_back(pt(v));
      if (corner[v] || v == start)
        break;
      const auto &inc = adj[v];
      size_t next = used[inc[0]] ? inc[1] : inc[0];
      if (used[next])
        break;
      e = next;
    }
    lines.push_back(line);
  };
  for (const auto &va : adj)
    if (corner[va.first])
      for (size_t e : va.second)
        if (!used[e])
          walk(va.first, e);
  for (size_t e = 0; e < fe.size(); e++)
    if (!used[e])
      walk(fe[e].first, e);  // a closed loop without corners
  return lines;
}

// Edge sizing of the protected curves: the target, but below the length of each polyline (a
// protecting ball larger than the gap between two corners trips Mesh_3 5.5's protection), and
// at a corner the smallest size of the curves that meet there.
struct Curve_sizing {
  typedef K::FT FT;
  const Domain *domain;
  double target;
  std::vector<double> curve;          // by curve index (1-based, in add_features order)
  std::map<Point, double> corner;     // end points
  FT operator()(const Point &p, const int dim, const Domain::Index &index) const {
    if (dim == 1) {
      int c = static_cast<int>(domain->curve_index(index));
      if (c >= 1 && c < static_cast<int>(curve.size()))
        return curve[(size_t)c];
    } else if (dim == 0) {
      auto it = corner.find(p);
      if (it != corner.end())
        return it->second;
    }
    return target;
  }
};

// Facet or cell size graded away from the feature curves: fine on them, growing by `grading`
// per metre of distance d from the nearest, capped at the scalar bound (a size that grows by
// less than the radius-edge bound per element keeps the transition well shaped).  scale < 1
// makes the facet distance bound from it: the scalar ratio facet_distance / facet_size kept,
// so facets near small features are as close to the surface, relative to their size, as in the
// body (a fixed bound of target/10 lets a facet chord a 35 degree wedge or a 0.5 mm rib).
struct Graded_size {
  typedef K::FT FT;
  const Segment_tree *curves;
  double fine, grading, cap, scale;
  template <typename Index>
  FT operator()(const Point &p, const int, const Index &) const {
    const double d = std::sqrt(CGAL::to_double(curves->squared_distance(p)));
    return std::min(cap, scale * (fine + grading * d));
  }
};

// The surface as a Surface_mesh; a triangle with a node out of range or one that makes it
// non-manifold is refused, named with `who` before "triangle N".
void surface_mesh(const RemeshSurf *in, Mesh &sm, const std::string &who) {
  for (int64_t i = 0; i < in->nv; i++)
    sm.add_vertex(Point(in->xyz[3 * i], in->xyz[3 * i + 1], in->xyz[3 * i + 2]));
  for (int64_t t = 0; t < in->nt; t++) {
    const int64_t *c = in->tris + 3 * t;
    for (int k = 0; k < 3; k++)
      if (c[k] < 0 || c[k] >= in->nv)
        throw Failure{REMESH_ERR_MESH, who + "triangle " + std::to_string(t) +
                                         " has a node out of range"};
    if (sm.add_face(V((Mesh::size_type)c[0]), V((Mesh::size_type)c[1]),
                    V((Mesh::size_type)c[2])) == Mesh::null_face())
      throw Failure{REMESH_ERR_MESH, who + "triangle " + std::to_string(t) +
                                       " makes the surface non-manifold"};
  }
}

int fail_exception(const char *what, char *msg, size_t len) {
  std::snprintf(msg, len, "CGAL Mesh_3 failed: %s", what);
  return REMESH_ERR_MESH;
}

// The library never prints: CGAL's warnings go to std::cerr by default, so silence them (its
// errors throw, and are caught at the extern "C" boundary).  Process-wide, set once.
void silent_warning(const char *, const char *, const char *, int, const char *) {}
void quiet_cgal() {
  static const bool once = (CGAL::set_warning_handler(silent_warning), true);
  (void)once;
}

// Runs body (which returns a status) with every exception turned into a status and a message;
// oom says where memory ran out.
template <typename Body>
int guarded(char *msg, size_t msglen, const char *oom, Body body) {
  try {
    return body();
  } catch (const Failure &f) {
    std::snprintf(msg, msglen, "%s", f.what.c_str());
    return f.status;
  } catch (const std::bad_alloc &) {
    std::snprintf(msg, msglen, "out of memory %s", oom);
    return REMESH_ERR_MEMORY;
  } catch (const std::exception &e) {
    return fail_exception(e.what(), msg, msglen);
  } catch (...) {
    return fail_exception("unknown exception", msg, msglen);
  }
}

}  // namespace

// Boundary nodes off the input surface by more than 0 and less than `tol` (m) are moved onto
// it; a move after which a tet at the node is not positive is undone (that node keeps Mesh_3's
// position).  Undoing is repeated until every tet at a moved node is positive: an undo can turn
// over a tet that passed before, when the tet's other moved node stays moved (a sliver whose
// two off-surface nodes go opposite ways).  Each pass that finds such a tet undoes at least one
// node, so it ends; a tet with all its nodes undone is as Mesh_3 left it.
static void snap_boundary_nodes(const Tree &tree, const std::vector<int64_t> &btris,
                                const int64_t *tets, int64_t ntets, double *xyz, double tol,
                                RemeshVolReport *rep) {
  std::vector<int64_t> nodes(btris);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  std::map<int64_t, Point> moved;  // node -> its position before the snap
  for (int64_t v : nodes) {
    Point p(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
    Point q = tree.closest_point(p);
    double d = std::sqrt(CGAL::to_double(CGAL::squared_distance(p, q)));
    if (d > 0 && d < tol) {
      moved.emplace(v, p);
      xyz[3 * v] = q.x();
      xyz[3 * v + 1] = q.y();
      xyz[3 * v + 2] = q.z();
    }
  }
  *rep = RemeshVolReport{0, 0, 0.0};
  if (moved.empty())
    return;
  auto pt = [&](int64_t v) { return Point(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]); };
  std::vector<int64_t> touched;  // tets with a moved node
  for (int64_t t = 0; t < ntets; t++) {
    const int64_t *c = tets + 4 * t;
    for (int k = 0; k < 4; k++)
      if (moved.count(c[k])) {
        touched.push_back(t);
        break;
      }
  }
  std::map<int64_t, bool> undone;
  for (bool again = true; again;) {
    again = false;
    for (int64_t t : touched) {
      const int64_t *c = tets + 4 * t;
      if (CGAL::orientation(pt(c[0]), pt(c[1]), pt(c[2]), pt(c[3])) == CGAL::POSITIVE)
        continue;
      for (int k = 0; k < 4; k++) {
        auto it = moved.find(c[k]);
        if (it != moved.end() && !undone[c[k]]) {
          xyz[3 * c[k]] = it->second.x();
          xyz[3 * c[k] + 1] = it->second.y();
          xyz[3 * c[k] + 2] = it->second.z();
          undone[c[k]] = true;
          again = true;
        }
      }
    }
  }
  for (const auto &m : moved) {
    auto u = undone.find(m.first);
    if (u != undone.end() && u->second) {
      rep->nundone++;
    } else {
      rep->nsnapped++;
      rep->max_snap = std::max(
          rep->max_snap, std::sqrt(CGAL::to_double(CGAL::squared_distance(m.second, pt(m.first)))));
    }
  }
}

extern "C" int remesh_snap_boundary_nodes(const RemeshSurf *surface, int64_t nbtris,
                                          const int64_t *btris, int64_t nnodes, int64_t ntets,
                                          const int64_t *tets, double *xyz, double tol,
                                          RemeshVolReport *rep, char *msg, size_t msglen) {
  quiet_cgal();
  return guarded(msg, msglen, "in the boundary snap", [&]() -> int {
    if (!surface || surface->nt < 1 || !rep || nbtris < 0 || ntets < 0 || nnodes < 0 ||
        (nbtris && !btris) || (ntets && !tets) || (nnodes && !xyz))
      throw Failure{REMESH_ERR_ARGUMENT, "snap: a NULL or empty argument"};
    if (!(tol > 0) || !std::isfinite(tol))
      throw Failure{REMESH_ERR_RANGE, "snap: tol = " + std::to_string(tol) +
                                        " m must be positive and finite"};
    for (int64_t i = 0; i < 3 * nbtris; i++)
      if (btris[i] < 0 || btris[i] >= nnodes)
        throw Failure{REMESH_ERR_RANGE, "snap: boundary triangle " + std::to_string(i / 3) +
                                          " has node " + std::to_string(btris[i]) +
                                          ", outside 0.." + std::to_string(nnodes - 1)};
    for (int64_t i = 0; i < 4 * ntets; i++)
      if (tets[i] < 0 || tets[i] >= nnodes)
        throw Failure{REMESH_ERR_RANGE, "snap: tet " + std::to_string(i / 4) + " has node " +
                                          std::to_string(tets[i]) + ", outside 0.." +
                                          std::to_string(nnodes - 1)};
    Mesh sm;
    surface_mesh(surface, sm, "snap: surface ");
    Tree tree(faces(sm).first, faces(sm).second, sm);
    tree.accelerate_distance_queries();
    std::vector<int64_t> b(btris, btris + 3 * nbtris);
    snap_boundary_nodes(tree, b, tets, ntets, xyz, tol, rep);
    msg[0] = 0;
    return REMESH_OK;
  });
}

// A remeshed surface must keep the orientation of the surface it resamples: a triangle whose
// normal points against the reference's at its centroid has been folded over onto its
// neighbour (seen after CGAL 5.5's isotropic remeshing of the worn chisel at 4 mm: a triangle
// on a plane face flipped across its neighbour's edge).  Such a fold makes a 180 degree "sharp"
// edge whose feature curve crosses another feature curve between their vertices, and Mesh_3's
// edge protection then shrinks its balls there to zero (Protect_edges_sizing_field.h's
// "minimal_size_ > 0 || sq_d > 0").  Nearly flat triangles (height < 1e-6 of the longest edge),
// of either surface, have no meaningful normal and are left out (the caller counts those of
// the remeshed surface as degenerate already).
extern "C" int remesh_count_flipped(const RemeshSurf *reference, const RemeshSurf *surface,
                                    int64_t *nflipped, double where[3], char *msg,
                                    size_t msglen) {
  *nflipped = 0;
  where[0] = where[1] = where[2] = 0;
  quiet_cgal();
  return guarded(msg, msglen, "checking the remeshed surface's orientation", [&]() -> int {
    if (!reference || !surface || reference->nt < 1 || !reference->xyz || !reference->tris ||
        surface->nt < 0 || (surface->nt && (!surface->xyz || !surface->tris)))
      throw Failure{REMESH_ERR_ARGUMENT, "flip check: a NULL or empty surface"};
    for (int64_t i = 0; i < 3 * surface->nt; i++)
      if (surface->tris[i] < 0 || surface->tris[i] >= surface->nv)
        throw Failure{REMESH_ERR_RANGE, "flip check: triangle " + std::to_string(i / 3) +
                                          " has node " + std::to_string(surface->tris[i]) +
                                          ", outside 0.." + std::to_string(surface->nv - 1)};
    Mesh sm;
    surface_mesh(reference, sm, "flip check: reference ");
    Tree tree(faces(sm).first, faces(sm).second, sm);
    tree.accelerate_distance_queries();
    for (int64_t t = 0; t < surface->nt; t++) {
      const int64_t *c = surface->tris + 3 * t;
      double n[3], m[3];
      if (!unit_normal(surface->xyz, c, n))
        continue;
      const double *a = surface->xyz + 3 * c[0], *b = surface->xyz + 3 * c[1],
                   *d = surface->xyz + 3 * c[2];
      Point g((a[0] + b[0] + d[0]) / 3, (a[1] + b[1] + d[1]) / 3, (a[2] + b[2] + d[2]) / 3);
      F f = tree.closest_point_and_primitive(g).second;
      if (!unit_normal(reference->xyz, reference->tris + 3 * (int64_t)f.idx(), m))
        continue;
      if (n[0] * m[0] + n[1] * m[1] + n[2] * m[2] < 0 && (*nflipped)++ == 0) {
        where[0] = g.x();
        where[1] = g.y();
        where[2] = g.z();
      }
    }
    msg[0] = 0;
    return REMESH_OK;
  });
}

extern "C" int remesh_kept_cells_boundary(int64_t nnodes, const double *xyz,
                                          const unsigned char *volume_node, int64_t ncells,
                                          const int64_t *cells, int64_t not_surface,
                                          int64_t *nbtris, int64_t **btris, char *msg,
                                          size_t msglen) {
  *nbtris = 0;
  *btris = NULL;
  return guarded(msg, msglen, "for the boundary of the kept tets", [&]() -> int {
    if (nnodes < 4 || ncells < 1 || !xyz || !cells)
      throw Failure{REMESH_ERR_ARGUMENT, "kept cells: fewer than 4 nodes or no cell"};
    for (int64_t i = 0; i < 4 * ncells; i++)
      if (cells[i] < 0 || cells[i] >= nnodes)
        throw Failure{REMESH_ERR_RANGE, "kept cells: cell " + std::to_string(i / 4) +
                                          " has node " + std::to_string(cells[i]) +
                                          ", outside 0.." + std::to_string(nnodes - 1)};
    auto pt = [&](int64_t v) { return Point(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]); };
    // every face by its sorted nodes; a key that occurs once is a face of exactly one cell
    std::vector<std::array<int64_t, 4>> keys((size_t)(4 * ncells));
    for (int64_t c = 0; c < ncells; c++)
      for (int i = 0; i < 4; i++) {
        std::array<int64_t, 4> &k = keys[(size_t)(4 * c + i)];
        for (int m = 0, j = 0; m < 4; m++)
          if (m != i)
            k[(size_t)j++] = cells[4 * c + m];
        std::sort(k.begin(), k.begin() + 3);
        k[3] = 4 * c + i;
      }
    std::sort(keys.begin(), keys.end());
    std::vector<char> once((size_t)(4 * ncells), 0);
    for (size_t a = 0; a < keys.size();) {
      size_t b = a + 1;
      while (b < keys.size() && std::equal(keys[a].begin(), keys[a].begin() + 3, keys[b].begin()))
        b++;
      if (b - a == 1)
        once[(size_t)keys[a][3]] = 1;
      a = b;
    }
    std::vector<int64_t> out;
    int64_t bad_faces = 0, first_bad = -1;
    std::vector<char> counted((size_t)nnodes, 0);
    int64_t inner_nodes = 0;
    for (int64_t c = 0; c < ncells; c++)
      for (int i = 0; i < 4; i++) {
        if (!once[(size_t)(4 * c + i)])
          continue;
        int64_t v[3];
        for (int m = 0, j = 0; m < 4; m++)
          if (m != i)
            v[j++] = cells[4 * c + m];
        if (CGAL::orientation(pt(v[0]), pt(v[1]), pt(v[2]), pt(cells[4 * c + i])) ==
            CGAL::POSITIVE)  // the inner node on the normal's side
          std::swap(v[1], v[2]);
        bool inner = false;
        for (int k = 0; k < 3; k++) {
          out.push_back(v[k]);
          if (volume_node && volume_node[v[k]]) {
            inner = true;
            if (!counted[(size_t)v[k]]) {
              counted[(size_t)v[k]] = 1;
              inner_nodes++;
            }
          }
        }
        if (inner && bad_faces++ == 0)
          first_bad = (int64_t)out.size() / 3 - 1;
      }
    auto centroid = [&](int64_t f) {
      Point g = CGAL::centroid(pt(out[(size_t)(3 * f)]), pt(out[(size_t)(3 * f + 1)]),
                               pt(out[(size_t)(3 * f + 2)]));
      char at[96];
      std::snprintf(at, sizeof at, "(%.6g, %.6g, %.6g) m", g.x(), g.y(), g.z());
      return std::string(at);
    };
    if (bad_faces > 0)
      throw Failure{REMESH_ERR_MESH,
                    "Mesh_3's kept tets have " + std::to_string(bad_faces) +
                        " boundary face(s) with " + std::to_string(inner_nodes) +
                        " node(s) inside the volume" +
                        (not_surface >= 0 ? " (" + std::to_string(not_surface) +
                                                " boundary face(s) outside its surface)"
                                          : std::string()) +
                        ", the first near " + centroid(first_bad) +
                        ": the boundary would leave the input surface (try another "
                        "target_edge or seed)"};
    // closed and manifold: faces of exactly one cell pair every edge (a 2-cycle), but cells
    // that meet along an edge only put it in four faces
    const int64_t nf = (int64_t)out.size() / 3;
    std::vector<std::array<int64_t, 3>> edges((size_t)(3 * nf));
    for (int64_t f = 0; f < nf; f++)
      for (int k = 0; k < 3; k++) {
        int64_t a = out[(size_t)(3 * f + k)], b = out[(size_t)(3 * f + (k + 1) % 3)];
        edges[(size_t)(3 * f + k)] = {std::min(a, b), std::max(a, b), f};
      }
    std::sort(edges.begin(), edges.end());
    int64_t bad_edges = 0, bad_face = -1;
    double where[3] = {0, 0, 0};
    for (size_t a = 0; a < edges.size();) {
      size_t b = a + 1;
      while (b < edges.size() && edges[b][0] == edges[a][0] && edges[b][1] == edges[a][1])
        b++;
      if (b - a != 2 && bad_edges++ == 0) {
        bad_face = edges[a][2];
        for (int k = 0; k < 3; k++)
          where[k] = 0.5 * (xyz[3 * edges[a][0] + k] + xyz[3 * edges[a][1] + k]);
      }
      a = b;
    }
    if (bad_edges > 0) {
      char at[128];
      std::snprintf(at, sizeof at, "(%.6g, %.6g, %.6g) m (boundary face %lld)", where[0],
                    where[1], where[2], (long long)bad_face);
      throw Failure{REMESH_ERR_MESH, "the boundary of Mesh_3's kept tets is not a closed "
                                     "manifold surface: " +
                                         std::to_string(bad_edges) +
                                         " edge(s) not in exactly two boundary faces (tets "
                                         "meeting along an edge only), the first at " +
                                         std::string(at) + " (try another target_edge or seed)"};
    }
    *btris = static_cast<int64_t *>(std::malloc(sizeof(int64_t) * out.size() + 1));
    if (!*btris)
      throw std::bad_alloc();
    std::memcpy(*btris, out.data(), sizeof(int64_t) * out.size());
    *nbtris = nf;
    msg[0] = 0;
    return REMESH_OK;
  });
}

extern "C" int cgal_tetrahedralise(const RemeshSurf *in, const RemeshVolOptions *opt,
                                   int64_t *nnodes, double **xyz, int64_t *ntets, int64_t **tets,
                                   RemeshSurf *boundary, char *msg, size_t msglen) {
  return cgal_tetrahedralise_graded(in, opt, NULL, nnodes, xyz, ntets, tets, boundary, msg,
                                    msglen);
}

extern "C" int cgal_tetrahedralise_graded(const RemeshSurf *in, const RemeshVolOptions *opt,
                                          const RemeshGrading *grading, int64_t *nnodes,
                                          double **xyz, int64_t *ntets, int64_t **tets,
                                          RemeshSurf *boundary, char *msg, size_t msglen) {
  return cgal_tetrahedralise_report(in, opt, grading, nnodes, xyz, ntets, tets, boundary, NULL,
                                    msg, msglen);
}

extern "C" int cgal_tetrahedralise_report(const RemeshSurf *in, const RemeshVolOptions *opt,
                                          const RemeshGrading *grading, int64_t *nnodes,
                                          double **xyz, int64_t *ntets, int64_t **tets,
                                          RemeshSurf *boundary, RemeshVolReport *rep, char *msg,
                                          size_t msglen) {
  RemeshVolReport snapped{0, 0, 0.0};
  if (rep)
    *rep = snapped;
  *nnodes = *ntets = 0;
  *xyz = NULL;
  *tets = NULL;
  std::memset(boundary, 0, sizeof *boundary);
  double *oxyz = NULL;
  int64_t *otets = NULL;
  char stats[96] = "";
  quiet_cgal();
  try {
    if (!in || in->nv < 4 || in->nt < 4 || !in->region)
      throw Failure{REMESH_ERR_ARGUMENT, "the surface has fewer than 4 nodes or triangles"};
    if (grading && !(grading->fine > 0 && grading->grading > 0 && std::isfinite(grading->fine) &&
                     std::isfinite(grading->grading)))
      throw Failure{REMESH_ERR_RANGE, "graded size field: fine = " +
                                        std::to_string(grading->fine) + " m and grading = " +
                                        std::to_string(grading->grading) +
                                        " must both be positive and finite"};
    if (grading && !(opt->facet_size > 0 && opt->cell_size > 0 && opt->facet_distance > 0))
      throw Failure{REMESH_ERR_RANGE, "graded size field: facet_size, cell_size and "
                                      "facet_distance must be positive (the field's caps)"};
    Mesh sm;
    surface_mesh(in, sm, "");
    if (!CGAL::is_closed(sm))
      throw Failure{REMESH_ERR_MESH, "the surface to tetrahedralise is not closed"};
    std::vector<std::vector<Point>> lines = feature_polylines(in, opt->feature_angle, opt->corner_angle);

    CGAL::Random rng(opt->seed);
    Domain domain(sm, &rng);
    domain.add_features(lines.begin(), lines.end());
    Curve_sizing sizing{&domain, opt->edge_size, std::vector<double>(lines.size() + 1,
                                                                       opt->edge_size), {}};
    double shortest = INFINITY;
    for (size_t i = 0; i < lines.size(); i++) {
      double len = 0;
      for (size_t k = 1; k < lines[i].size(); k++)
        len += std::sqrt(CGAL::squared_distance(lines[i][k - 1], lines[i][k]));
      shortest = std::min(shortest, len);
      double h = std::min(opt->edge_size, 0.9 * len);
      sizing.curve[i + 1] = h;
      for (const Point *q : {&lines[i].front(), &lines[i].back()}) {
        auto it = sizing.corner.find(*q);
        if (it == sizing.corner.end())
          sizing.corner.emplace(*q, h);
        else
          it->second = std::min(it->second, h);
      }
    }
    std::snprintf(stats, sizeof stats, " (%zu feature curves, shortest %.3g m)", lines.size(),
                  shortest);
    // the graded field measures the distance to every feature segment (a surface without
    // feature curves has nothing to grade from: scalar sizes)
    std::vector<Segment> segments;
    for (const auto &line : lines)
      for (size_t k = 1; k < line.size(); k++)
        segments.emplace_back(line[k - 1], line[k]);
    Segment_tree curves(segments.begin(), segments.end());
    const bool graded = grading && !segments.empty();
    if (graded)
      curves.accelerate_distance_queries();
    auto mesh = [&](const Criteria &criteria) {
      return CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude());
    };
    C3t3 c3t3 =
        graded ? mesh(Criteria(params::edge_size = sizing, params::facet_angle = opt->facet_angle,
                               params::facet_size = Graded_size{&curves, grading->fine,
                                                                grading->grading, opt->facet_size,
                                                                1.0},
                               params::facet_distance =
                                   Graded_size{&curves, grading->fine, grading->grading,
                                               opt->facet_distance,
                                               opt->facet_distance / opt->facet_size},
                               params::cell_radius_edge_ratio = opt->radius_edge,
                               params::cell_size = Graded_size{&curves, grading->fine,
                                                               grading->grading, opt->cell_size,
                                                               1.0}))
               : mesh(Criteria(params::edge_size = sizing, params::facet_angle = opt->facet_angle,
                               params::facet_size = opt->facet_size,
                               params::facet_distance = opt->facet_distance,
                               params::cell_radius_edge_ratio = opt->radius_edge,
                               params::cell_size = opt->cell_size));
    if (opt->perturb)
      CGAL::perturb_mesh_3(c3t3, domain, params::time_limit = 0);
    if (opt->exude)
      CGAL::exude_mesh_3(c3t3, params::time_limit = 0);
    if (c3t3.number_of_cells_in_complex() == 0)
      throw Failure{REMESH_ERR_MESH, "Mesh_3 produced no tetrahedra (is the surface closed and "
                                   "outward oriented, the sizes not larger than the part?)"};

    typedef Tr::Vertex_handle Vh;
    std::map<Vh, int64_t> index;
    std::vector<Vh> order;
    auto id = [&](Vh v) {
      auto it = index.find(v);
      if (it != index.end())
        return it->second;
      int64_t i = static_cast<int64_t>(order.size());
      index.emplace(v, i);
      order.push_back(v);
      return i;
    };
    const int64_t nc = static_cast<int64_t>(c3t3.number_of_cells_in_complex());
    otets = static_cast<int64_t *>(std::malloc(sizeof(int64_t) * 4 * (size_t)nc));
    if (!otets)
      throw std::bad_alloc();
    std::vector<int64_t> cells((size_t)(4 * nc));  // Mesh_3's vertex order, for the boundary
    int64_t t = 0;
    for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c, ++t) {
      for (int k = 0; k < 4; k++)
        cells[(size_t)(4 * t + k)] = otets[4 * t + k] = id(c->vertex(k));
      const Point &p0 = c->vertex(0)->point().point(), &p1 = c->vertex(1)->point().point(),
                  &p2 = c->vertex(2)->point().point(), &p3 = c->vertex(3)->point().point();
      if (CGAL::orientation(p0, p1, p2, p3) == CGAL::NEGATIVE)
        std::swap(otets[4 * t + 2], otets[4 * t + 3]);
    }
    // The boundary is every face of exactly one kept cell (its neighbour across the face is
    // not in the complex), outward, with the region of the nearest input triangle: closed and
    // consistent with the tets (remesh_kept_cells_boundary refuses a non-manifold edge).
    // Mesh_3's own surface facets (facets in complex) can disagree with its kept cells next to
    // a flat tet on a rib wall (a facet between two kept cells, or a kept cell's face missing),
    // which left boundary triangles that were not faces of exactly one tet.  Such a face lies
    // on the input surface when its nodes do (Mesh_3 puts them there); one with a node inside
    // the volume would not: refused.  The domain has one subdomain, so "the neighbour is not
    // in the complex" and "the face belongs to one kept cell" are the same.
    const int64_t nv = static_cast<int64_t>(order.size());
    std::vector<unsigned char> volume_node((size_t)nv);
    for (int64_t i = 0; i < nv; i++)
      volume_node[(size_t)i] = order[(size_t)i]->in_dimension() == 3;
    int64_t not_surface = 0;
    for (auto it = c3t3.cells_in_complex_begin(); it != c3t3.cells_in_complex_end(); ++it)
      for (int i = 0; i < 4; i++)
        if (!c3t3.is_in_complex(it->neighbor(i)) && !c3t3.is_in_complex(it, i))
          not_surface++;
    std::vector<double> pts((size_t)(3 * nv));
    for (int64_t i = 0; i < nv; i++) {
      const Point &p = order[(size_t)i]->point().point();
      pts[(size_t)(3 * i)] = p.x();
      pts[(size_t)(3 * i + 1)] = p.y();
      pts[(size_t)(3 * i + 2)] = p.z();
    }
    int64_t nb = 0, *bt = NULL;
    char bmsg[512];
    int brc = remesh_kept_cells_boundary(nv, pts.data(), volume_node.data(), nc, cells.data(),
                                         not_surface, &nb, &bt, bmsg, sizeof bmsg);
    if (brc == REMESH_ERR_MEMORY)
      throw std::bad_alloc();
    if (brc)
      throw Failure{brc, bmsg};
    std::vector<int64_t> btris(bt, bt + 3 * nb);
    std::free(bt);
    auto reg = sm.add_property_map<F, int>("f:region", -1).first;
    for (F f : sm.faces())
      reg[f] = in->region[f.idx()];
    Tree tree(faces(sm).first, faces(sm).second, sm);
    tree.accelerate_distance_queries();
    std::vector<int32_t> bregion((size_t)nb);
    for (int64_t f = 0; f < nb; f++) {
      const double *a = &pts[(size_t)(3 * btris[(size_t)(3 * f)])];
      const double *b = &pts[(size_t)(3 * btris[(size_t)(3 * f + 1)])];
      const double *d = &pts[(size_t)(3 * btris[(size_t)(3 * f + 2)])];
      Point g = CGAL::centroid(Point(a[0], a[1], a[2]), Point(b[0], b[1], b[2]),
                               Point(d[0], d[1], d[2]));
      bregion[(size_t)f] = reg[tree.closest_point_and_primitive(g).second];
    }
    oxyz = static_cast<double *>(std::malloc(sizeof(double) * 3 * (size_t)nv));
    boundary->nt = static_cast<int64_t>(bregion.size());
    boundary->tris = static_cast<int64_t *>(std::malloc(sizeof(int64_t) * btris.size() + 1));
    boundary->region = static_cast<int32_t *>(std::malloc(sizeof(int32_t) * bregion.size() + 1));
    if (!oxyz || !boundary->tris || !boundary->region)
      throw std::bad_alloc();
    for (int64_t i = 0; i < nv; i++) {
      const Point &p = order[(size_t)i]->point().point();
      oxyz[3 * i] = p.x();
      oxyz[3 * i + 1] = p.y();
      oxyz[3 * i + 2] = p.z();
    }
    // Mesh_3's refinement can leave a surface vertex a few tens of nanometres off the input
    // (measured: 27 nm on one BRS design point at 12 mm): a boundary node off it by less than
    // 1e-5 of the facet size goes onto its closest input point, unless that would turn one of
    // its tets over.
    snap_boundary_nodes(tree, btris, otets, nc, oxyz, 1e-5 * opt->facet_size, &snapped);
    if (rep)
      *rep = snapped;
    std::memcpy(boundary->tris, btris.data(), sizeof(int64_t) * btris.size());
    std::memcpy(boundary->region, bregion.data(), sizeof(int32_t) * bregion.size());
    boundary->nv = nv;
    *nnodes = nv;
    *xyz = oxyz;
    *ntets = nc;
    *tets = otets;
    msg[0] = 0;
    return REMESH_OK;
  } catch (const Failure &f) {
    std::snprintf(msg, msglen, "%s", f.what.c_str());
    std::free(oxyz);
    std::free(otets);
    remesh_surf_free(boundary);
    return f.status;
  } catch (const std::bad_alloc &) {
    std::free(oxyz);
    std::free(otets);
    remesh_surf_free(boundary);
    std::snprintf(msg, msglen, "out of memory in Mesh_3");
    return REMESH_ERR_MEMORY;
  } catch (const std::exception &e) {
    std::free(oxyz);
    std::free(otets);
    remesh_surf_free(boundary);
    int rc = fail_exception(e.what(), msg, msglen);
    size_t used = std::strlen(msg);
    std::snprintf(msg + used, msglen - used, "%s", stats);
    return rc;
  } catch (...) {
    std::free(oxyz);
    std::free(otets);
    remesh_surf_free(boundary);
    return fail_exception("unknown exception", msg, msglen);
  }
}
