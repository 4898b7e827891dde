// remesh plugin, CGAL translation unit 1 of 2: the surface.  Closed-surface check with the
// location of the first self-intersection or degenerate triangle, sharp-edge detection and
// isotropic remeshing with sharp edges and region boundaries constrained (CGAL 5.5 PMP).
// Everything is behind extern "C" (remesh.h); every exception is caught here.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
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
typedef Mesh::Edge_index E;
typedef Mesh::Halfedge_index H;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Failure {
  int status;
  std::string what;
};

// Triangles -> Surface_mesh, face i = triangle i.  Refuses open or non-manifold input.
void build(const RemeshSurf *in, Mesh &m) {
  if (!in || in->nv < 4 || in->nt < 4 || !in->xyz || !in->tris)
    throw Failure{REMESH_ERR_ARGUMENT, "the surface has fewer than 4 nodes or triangles"};
  m.reserve(static_cast<Mesh::size_type>(in->nv), static_cast<Mesh::size_type>(3 * in->nt / 2),
            static_cast<Mesh::size_type>(in->nt));
  for (int64_t i = 0; i < in->nv; i++)
    m.add_vertex(Point(in->xyz[3 * i], in->xyz[3 * i + 1], in->xyz[3 * i + 2]));
  for (int64_t t = 0; t < in->nt; t++) {
    const int64_t *c = in->tris + 3 * t;
    for (int k = 0; k < 3; k++)
      if (c[k] < 0 || c[k] >= in->nv)
        throw Failure{REMESH_ERR_MESH, "triangle " + std::to_string(t) + " has node " +
                                         std::to_string(c[k]) + " out of range"};
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0])
      throw Failure{REMESH_ERR_MESH, "triangle " + std::to_string(t) + " repeats a node"};
    F f = m.add_face(V(static_cast<Mesh::size_type>(c[0])), V(static_cast<Mesh::size_type>(c[1])),
                     V(static_cast<Mesh::size_type>(c[2])));
    if (f == Mesh::null_face()) {
      const double *p = in->xyz + 3 * c[0];
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "triangle %lld (near %.6g, %.6g, %.6g m) makes the surface non-manifold or "
                    "inconsistently oriented",
                    static_cast<long long>(t), p[0], p[1], p[2]);
      throw Failure{REMESH_ERR_MESH, buf};
    }
  }
  if (!CGAL::is_closed(m))
    throw Failure{REMESH_ERR_MESH, "the surface is not closed (it has border edges)"};
}

Point centroid(const Mesh &m, F f) {
  H h = m.halfedge(f);
  const Point &a = m.point(m.source(h)), &b = m.point(m.target(h)),
              &c = m.point(m.target(m.next(h)));
  return CGAL::centroid(a, b, c);
}

// Sharp edges (normals differ by more than angle) plus region boundaries.
template <class ECM, class RM>
void mark_features(Mesh &m, double angle, ECM ecm, RM reg) {
  for (E e : m.edges())
    put(ecm, e, false);
  PMP::detect_sharp_edges(m, angle, ecm);
  for (E e : m.edges()) {
    H h = m.halfedge(e);
    if (reg[m.face(h)] != reg[m.face(m.opposite(h))])
      put(ecm, e, true);
  }
}

template <class ECM>
void feature_length(const Mesh &m, ECM ecm, double *len, int64_t *n) {
  double s = 0;
  int64_t c = 0;
  for (E e : m.edges())
    if (get(ecm, e)) {
      s += std::sqrt(CGAL::squared_distance(m.point(m.vertex(e, 0)), m.point(m.vertex(e, 1))));
      c++;
    }
  *len = s;
  *n = c;
}

int fail(const Failure &f, char *msg, size_t len) {
  std::snprintf(msg, len, "%s", f.what.c_str());
  return f.status;
}

int fail_exception(const char *what, char *msg, size_t len) {
  std::snprintf(msg, len, "CGAL failed: %s", what);
  return REMESH_ERR_MESH;
}

// The library never prints: CGAL's warnings go to std::cerr by default, so silence them (its
// errors throw, and are caught at the extern "C" boundary).  Process-wide, set once.
void silent_warning(const char *, const char *, const char *, int, const char *) {}
void quiet_cgal() {
  static const bool once = (CGAL::set_warning_handler(silent_warning), true);
  (void)once;
}

}  // namespace

extern "C" void remesh_surf_free(RemeshSurf *s) {
  if (!s)
    return;
  std::free(s->xyz);
  std::free(s->tris);
  std::free(s->region);
  std::memset(s, 0, sizeof *s);
}

extern "C" int cgal_check_surface(const RemeshSurf *in, RemeshCheck *chk, char *msg,
                                  size_t msglen) {
  quiet_cgal();
  try {
    Mesh m;
    build(in, m);
    chk->nself = chk->ndegenerate = 0;
    chk->tri[0] = chk->tri[1] = -1;
    chk->where[0] = chk->where[1] = chk->where[2] = 0;
    std::vector<std::pair<F, F>> pairs;
    PMP::self_intersections(faces(m), m, std::back_inserter(pairs));
    for (auto &p : pairs)
      if (p.second < p.first)
        std::swap(p.first, p.second);
    std::sort(pairs.begin(), pairs.end());
    for (F f : m.faces())
      if (PMP::is_degenerate_triangle_face(f, m)) {
        if (chk->ndegenerate == 0 && pairs.empty()) {
          chk->tri[0] = static_cast<int64_t>(f.idx());
          Point c = centroid(m, f);
          chk->where[0] = c.x();
          chk->where[1] = c.y();
          chk->where[2] = c.z();
        }
        chk->ndegenerate++;
      }
    chk->nself = static_cast<int64_t>(pairs.size());
    if (!pairs.empty()) {
      F a = pairs[0].first, b = pairs[0].second;
      chk->tri[0] = static_cast<int64_t>(a.idx());
      chk->tri[1] = static_cast<int64_t>(b.idx());
      Point ca = centroid(m, a), cb = centroid(m, b);
      chk->where[0] = 0.5 * (ca.x() + cb.x());
      chk->where[1] = 0.5 * (ca.y() + cb.y());
      chk->where[2] = 0.5 * (ca.z() + cb.z());
    }
    if (chk->nself == 0 && chk->ndegenerate == 0 && !PMP::is_outward_oriented(m)) {
      std::snprintf(msg, msglen, "the surface is oriented inward (normals must point out)");
      return REMESH_ERR_MESH;
    }
    msg[0] = 0;
    return REMESH_OK;
  } catch (const Failure &f) {
    return fail(f, msg, msglen);
  } catch (const std::bad_alloc &) {
    std::snprintf(msg, msglen, "out of memory checking the surface");
    return REMESH_ERR_MEMORY;
  } catch (const std::exception &e) {
    return fail_exception(e.what(), msg, msglen);
  } catch (...) {
    return fail_exception("unknown exception", msg, msglen);
  }
}

extern "C" int cgal_remesh_surface(const RemeshSurf *in, const RemeshSurfOptions *opt,
                                   RemeshSurf *out, RemeshSurfReport *rep, char *msg,
                                   size_t msglen) {
  std::memset(out, 0, sizeof *out);
  quiet_cgal();
  try {
    if (!in->region)
      throw Failure{REMESH_ERR_ARGUMENT, "the surface has no region ids"};
    if (!(opt->target > 0) || !std::isfinite(opt->target))
      throw Failure{REMESH_ERR_RANGE, "target edge length must be > 0"};
    Mesh m;
    build(in, m);
    auto reg = m.add_property_map<F, int>("f:region", -1).first;
    for (F f : m.faces())
      reg[f] = in->region[f.idx()];
    auto ecm = m.add_property_map<E, bool>("e:feature", false).first;
    mark_features(m, opt->feature_angle, ecm, reg);
    feature_length(m, ecm, &rep->feature_length_in, &rep->nfeature_edges_in);

    // Corners of the feature graph (degree != 2) never move.
    auto vcm = m.add_property_map<V, bool>("v:corner", false).first;
    auto mark_corners = [&]() {
      for (V v : m.vertices()) {
        int deg = 0;
        for (H h : CGAL::halfedges_around_target(v, m))
          deg += get(ecm, m.edge(h)) ? 1 : 0;
        vcm[v] = deg != 0 && deg != 2;
      }
    };
    mark_corners();

    if (opt->protect) {
      // PHYSICS.md 5: protected constraints must be <= 4/3 target; split them to the target.
      std::vector<E> fe;
      for (E e : m.edges())
        if (ecm[e])
          fe.push_back(e);
      PMP::split_long_edges(fe, opt->target, m, CGAL::parameters::edge_is_constrained_map(ecm));
      // the faces the splits created have no region yet: they inherit it across a
      // non-constrained edge from the face they were cut from
      for (bool again = true; again;) {
        again = false;
        for (F f : m.faces()) {
          if (reg[f] >= 0)
            continue;
          for (H h : CGAL::halfedges_around_face(m.halfedge(f), m)) {
            F g = m.face(m.opposite(h));
            if (!ecm[m.edge(h)] && g != Mesh::null_face() && reg[g] >= 0) {
              reg[f] = reg[g];
              again = true;
              break;
            }
          }
        }
      }
      for (F f : m.faces())
        if (reg[f] < 0)
          throw Failure{REMESH_ERR_MESH, "a face lost its region while splitting feature edges"};
    }
    if (opt->iterations > 0)
      PMP::isotropic_remeshing(faces(m), opt->target, m,
                               CGAL::parameters::number_of_iterations(
                                   static_cast<unsigned int>(opt->iterations))
                                   .edge_is_constrained_map(ecm)
                                   .vertex_is_constrained_map(vcm)
                                   .protect_constraints(opt->protect != 0)
                                   .face_patch_map(reg));
    m.collect_garbage();
    for (F f : m.faces())
      if (reg[f] < 0)
        throw Failure{REMESH_ERR_MESH, "remeshing left a face without a region"};
    feature_length(m, ecm, &rep->feature_length_out, &rep->nfeature_edges_out);
    // flips next to protected collinear feature nodes can leave a zero-area triangle
    rep->ndegenerate_out = 0;
    for (F f : m.faces()) {
      H h = m.halfedge(f);
      const Point &a = m.point(m.source(h)), &b = m.point(m.target(h)),
                  &c = m.point(m.target(m.next(h)));
      double l2 = std::max({CGAL::squared_distance(a, b), CGAL::squared_distance(b, c),
                            CGAL::squared_distance(c, a)});
      double area = std::sqrt(CGAL::squared_area(a, b, c));
      // nearly flat (height below 1e-6 of the longest edge): its normal is noise
      if (PMP::is_degenerate_triangle_face(f, m) || 2 * area <= 1e-6 * l2)
        rep->ndegenerate_out++;
    }

    out->nv = static_cast<int64_t>(m.number_of_vertices());
    out->nt = static_cast<int64_t>(m.number_of_faces());
    out->xyz = static_cast<double *>(std::malloc(sizeof(double) * 3 * (size_t)out->nv));
    out->tris = static_cast<int64_t *>(std::malloc(sizeof(int64_t) * 3 * (size_t)out->nt));
    out->region = static_cast<int32_t *>(std::malloc(sizeof(int32_t) * (size_t)out->nt));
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
      for (V v : CGAL::vertices_around_face(m.halfedge(f), m))
        out->tris[3 * t + k++] = static_cast<int64_t>(v.idx());
      out->region[t++] = reg[f];
    }
    msg[0] = 0;
    return REMESH_OK;
  } catch (const Failure &f) {
    remesh_surf_free(out);
    return fail(f, msg, msglen);
  } catch (const std::bad_alloc &) {
    remesh_surf_free(out);
    std::snprintf(msg, msglen, "out of memory remeshing the surface");
    return REMESH_ERR_MEMORY;
  } catch (const std::exception &e) {
    remesh_surf_free(out);
    return fail_exception(e.what(), msg, msglen);
  } catch (...) {
    remesh_surf_free(out);
    return fail_exception("unknown exception", msg, msglen);
  }
}
