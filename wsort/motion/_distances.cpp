// Compiled core of wsort.motion.collision: the remembered-distance queries and the path walk of a
// CollisionScene, on coal's distance queries, with no Python call per configuration.
//
// It is the same algorithm as the Python core (distance_core.PyDistances), which stays the reference and the
// fallback: per pair group a remembered configuration and step clearance, lower bounds from per-group
// lever bounds, groups computed in order of their bounds until none can be closer. The arm's forward
// kinematics is a chain of revolute joints (oMi = oMparent * placement * R(axis, q), as pinocchio composes
// it); the geometry is coal's own primitives and convex hulls (a robot's collision meshes), built from the
// parameters (a hull: its vertices and triangles) the Python side reads off the pinocchio geometry model.
// tests/test_motion_collision.py and tests/test_motion_distance_cores.py check both cores against every pair
// computed by pinocchio.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <coal/collision_object.h>
#include <coal/config.hh>
#include <coal/distance.h>
#include <coal/shape/convex.h>
#include <coal/shape/geometric_shapes.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace py = pybind11;
using coal::Matrix3s;
using coal::Transform3s;
using coal::Vec3s;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<long, py::array::c_style | py::array::forcecast>;

Transform3s transform_from(const double* m) {  // a row-major 4x4 homogeneous matrix
  Matrix3s R;
  R << m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10];
  return Transform3s(R, Vec3s(m[3], m[7], m[11]));
}

std::shared_ptr<coal::CollisionGeometry> shape_from(const py::tuple& spec) {
  const auto kind = spec[0].cast<std::string>();
  std::shared_ptr<coal::CollisionGeometry> g;
  if (kind == "box") {  // full edge lengths
    g = std::make_shared<coal::Box>(spec[1].cast<double>(), spec[2].cast<double>(), spec[3].cast<double>());
  } else if (kind == "cylinder") {  // radius, full length
    g = std::make_shared<coal::Cylinder>(spec[1].cast<double>(), spec[2].cast<double>());
  } else if (kind == "sphere") {
    g = std::make_shared<coal::Sphere>(spec[1].cast<double>());
  } else if (kind == "capsule") {  // radius, full length
    g = std::make_shared<coal::Capsule>(spec[1].cast<double>(), spec[2].cast<double>());
  } else if (kind == "convex") {  // vertices (n, 3) [m] and triangles (m, 3) of a convex hull
    const auto vertices = spec[1].cast<Array>();
    const auto triangles = spec[2].cast<IntArray>();
    if (vertices.ndim() != 2 || vertices.shape(1) != 3 || triangles.ndim() != 2 || triangles.shape(1) != 3)
      throw std::invalid_argument("convex: expected vertices of shape (n, 3) and triangles of shape (m, 3)");
    const long nv = vertices.shape(0), nt = triangles.shape(0);
    auto points = std::make_shared<std::vector<Vec3s>>();
    points->reserve(nv);
    const double* v = vertices.data();
    for (long i = 0; i < nv; ++i) points->emplace_back(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    auto polygons = std::make_shared<std::vector<coal::Triangle>>();
    polygons->reserve(nt);
    const long* t = triangles.data();
    for (long i = 0; i < 3 * nt; ++i)
      if (t[i] < 0 || t[i] >= nv) throw std::invalid_argument("convex: a triangle's vertex index is out of range");
    for (long i = 0; i < nt; ++i)
      polygons->emplace_back(static_cast<coal::Triangle::index_type>(t[3 * i]),
                             static_cast<coal::Triangle::index_type>(t[3 * i + 1]),
                             static_cast<coal::Triangle::index_type>(t[3 * i + 2]));
    g = std::make_shared<coal::Convex<coal::Triangle>>(points, static_cast<unsigned int>(nv), polygons,
                                                       static_cast<unsigned int>(nt));
  } else {
    throw std::invalid_argument("unsupported shape kind: " + kind);
  }
  g->computeLocalAABB();
  return g;
}

// A shape built once and shared by the scenes that pass it (a convex hull: its neighbour lists take a while)
struct Shape {
  std::shared_ptr<coal::CollisionGeometry> geometry;
};

class Distances {
 public:
  Distances(IntArray joint_parent, Array joint_placement, Array joint_axis, IntArray object_parent,
            Array object_placement, const py::list& shapes, IntArray pair_first, IntArray pair_second,
            IntArray pair_group, Array share, Array lever, long n_env)
      : n_env_(n_env) {
    const long nj = joint_parent.shape(0);
    nq_ = nj - 1;
    if (joint_placement.size() != nj * 16 || joint_axis.size() != nj * 3)
      throw std::invalid_argument("joint arrays: expected (njoints,), (njoints, 4, 4), (njoints, 3)");
    for (long j = 0; j < nj; ++j) {
      parent_.push_back(joint_parent.at(j));
      placement_.push_back(transform_from(joint_placement.data() + 16 * j));
      const double* a = joint_axis.data() + 3 * j;
      axis_.emplace_back(a[0], a[1], a[2]);
      int aligned = -1;  // RX, RY, RZ (a unit axis): the rotation as pinocchio computes those joints
      for (int k = 0; k < 3; ++k)
        if (a[k] == 1.0 && a[(k + 1) % 3] == 0.0 && a[(k + 2) % 3] == 0.0) aligned = k;
      aligned_.push_back(aligned);
      if (j > 0 && parent_.back() >= j) throw std::invalid_argument("joints must come after their parents");
    }
    const long no = object_parent.shape(0);
    if (object_placement.size() != no * 16 || static_cast<long>(shapes.size()) != no)
      throw std::invalid_argument("object arrays: expected (n_objects,), (n_objects, 4, 4) and n_objects shapes");
    for (long o = 0; o < no; ++o) {
      object_joint_.push_back(object_parent.at(o));
      if (object_joint_.back() < 0 || object_joint_.back() >= nj)
        throw std::invalid_argument("object_parent: expected joint indices in [0, njoints)");
      object_placement_.push_back(transform_from(object_placement.data() + 16 * o));
      const py::handle shape = shapes[o];
      geometry_.push_back(py::isinstance<Shape>(shape) ? shape.cast<const Shape&>().geometry
                                                       : shape_from(shape.cast<py::tuple>()));
    }
    const long np = pair_first.shape(0);
    const long ng = share.shape(0);
    functors_.reserve(np);  // built in place: no copies of their solvers when the vectors grow
    requests_.reserve(np);
    if (lever.size() != ng * nq_) throw std::invalid_argument("lever: expected (n_groups, nq)");
    if (pair_second.shape(0) != np || pair_group.shape(0) != np)
      throw std::invalid_argument("pairs: expected pair_first, pair_second and pair_group of one length");
    pairs_of_.resize(ng);
    for (long k = 0; k < np; ++k) {
      first_.push_back(pair_first.at(k));
      second_.push_back(pair_second.at(k));
      group_of_.push_back(pair_group.at(k));
      pairs_of_.at(group_of_.back()).push_back(k);
      // as pinocchio's GeometryData sets up a pair: its own functor, request (GJK guess cached) and result
      functors_.emplace_back(geometry_.at(first_.back()).get(), geometry_.at(second_.back()).get());
      requests_.emplace_back(true);
      requests_.back().enable_cached_gjk_guess = true;
    }
    results_.resize(np);
    share_.assign(share.data(), share.data() + ng);
    lever_.assign(lever.data(), lever.data() + ng * nq_);
    q_at_.assign(ng * nq_, 0.0);
    c_at_.assign(ng, -kInf);
    touching_.assign(ng, false);
    oMi_.resize(nj);
    oMg_.resize(no);
    q_now_.resize(nq_);
    joint_stamp_.assign(nj, 0);
    object_stamp_.assign(no, 0);
    lower_.resize(ng);
    done_.resize(ng);
    // the objects fixed in the base frame are placed once, as they would be placed at any q
    oMi_[0] = Transform3s::Identity();
    for (long o = 0; o < no; ++o)
      if (object_joint_[o] == 0) oMg_[o] = oMi_[0] * object_placement_[o];
  }

  double clearance(Array q) {
    check_size(q);
    place(q.data());
    return clearance_placed(q.data());
  }

  bool in_collision(Array q) {
    const double* qd = q.data();
    std::vector<char> need = place_and_select(q);
    const long ng = static_cast<long>(need.size());
    for (long i = 0; i < ng; ++i) {  // the groups that touched at their last query first
      if (need[i] && touching_[i]) {
        if (compute(i, qd).second <= 0.0) return true;
        need[i] = false;
      }
    }
    if (std::none_of(need.begin(), need.end(), [](char c) { return c != 0; })) return false;
    return least_distance(need, qd) <= 0.0;
  }

  // The pair index of the closest penetrating pair (obstacle pairs first), or -1.
  long contact(Array q) {
    const double* qd = q.data();
    std::vector<char> need = place_and_select(q);
    const long ng = static_cast<long>(need.size());
    const long n_need = std::count(need.begin(), need.end(), 1);
    if (n_need > 1 && least_distance(need, qd) > 0.0) return -1;
    bool found = false;
    std::tuple<bool, double, long, long> best;
    for (long i = 0; i < ng; ++i) {
      if (!need[i]) continue;
      const auto [k, d] = compute(i, qd);
      if (d <= 0.0) {
        const std::tuple<bool, double, long, long> hit{i >= n_env_, d, i, k};
        if (!found || hit < best) best = hit;
        found = true;
      }
    }
    return found ? std::get<3>(best) : -1;
  }

  // Conservative advancement over a fine grid of configurations qs (N, nq) with accumulated motion bounds
  // cum (N,): the second half walked back from the end, then the first half from the start. Returns the
  // index of the first grid point found colliding (-1 when free), the number of clearances computed and
  // the least clearance met.
  std::tuple<long, long, double> walk(Array qs, Array cum, double floor) {
    const long n = qs.shape(0);
    if (qs.ndim() != 2 || qs.shape(1) != nq_ || cum.shape(0) != n || n < 2)
      throw std::invalid_argument("walk: expected qs (N, nq) and cum (N,) with N >= 2");
    const double* Q = qs.data();
    const double* C = cum.data();
    const long fine = n - 1, mid = fine / 2;
    long n_eval = 0;
    double lowest = kInf;
    const long starts[2] = {fine, 0}, steps[2] = {-1, 1};
    for (int h = 0; h < 2; ++h) {
      long i = starts[h];
      const long step = steps[h];
      while (true) {
        place(Q + i * nq_);
        const double d = clearance_placed(Q + i * nq_);
        ++n_eval;
        lowest = std::min(lowest, d);
        if (d <= 0.0) return {i, n_eval, lowest};
        if (i == mid) break;
        const double reach = std::max(d, floor);
        if (step > 0) {
          const long j = static_cast<long>(std::upper_bound(C, C + n, C[i] + reach) - C) - 1;
          i = std::min(std::max(j, i + 1), mid);
        } else {
          const long j = static_cast<long>(std::lower_bound(C, C + n, C[i] - reach) - C);
          i = std::max(std::min(j, i - 1), mid);
        }
      }
    }
    return {-1, n_eval, lowest};
  }

 private:
  void check_size(const Array& q) const {
    if (q.ndim() != 1 || q.shape(0) != nq_)
      throw std::invalid_argument("configuration: expected shape (" + std::to_string(nq_) + ",)");
  }

  // Place the geometry at q; per group, whether its lower bound leaves it possibly touching (<= 0).
  std::vector<char> place_and_select(const Array& q) {
    check_size(q);
    place(q.data());
    std::vector<char> need(share_.size());
    for (size_t i = 0; i < need.size(); ++i) need[i] = lower_[i] <= 0.0;
    return need;
  }

  // Place the geometry at q: the lower bounds now, the joints and objects when a distance needs them (most
  // queries compute a few groups; placing every object at every query was a tenth of the walk's time).
  void place(const double* q) {
    std::copy(q, q + nq_, q_now_.begin());
    ++stamp_;
    const long ng = static_cast<long>(share_.size());
    for (long i = 0; i < ng; ++i) {
      double b = 0.0;
      const double* qa = &q_at_[i * nq_];
      const double* lv = &lever_[i * nq_];
      for (long j = 0; j < nq_; ++j) b += std::abs(qa[j] - q[j]) * lv[j];
      lower_[i] = c_at_[i] - b;
    }
  }

  // The groups in the order of their lower bounds (ties by index, as a stable sort orders them), each computed
  // while its bound is below the least step clearance found. The next group is picked from those left when
  // needed: most queries compute a few of the groups, and sorting them all took a tenth of a query.
  double clearance_placed(const double* q) {
    const long ng = static_cast<long>(lower_.size());
    std::fill(done_.begin(), done_.end(), 0);
    double best = kInf;
    for (long n = 0; n < ng; ++n) {
      long i = -1;
      for (long k = 0; k < ng; ++k)
        if (!done_[k] && (i < 0 || lower_[k] < lower_[i])) i = k;
      if (lower_[i] >= best) break;  // this group, and every later one, is no closer than the least found
      done_[i] = 1;
      best = std::min(best, share_[i] * compute(i, q).second);
    }
    return best;
  }

  // The pose of joint j at the placed configuration (oMi = oMparent * placement * R(axis, q), as pinocchio
  // composes it), computed once per placement.
  const Transform3s& joint_pose(long j) {
    if (j == 0 || joint_stamp_[j] == stamp_) return oMi_[j];
    const Transform3s& parent = joint_pose(parent_[j]);
    const double qj = q_now_[j - 1];
    const double s = std::sin(qj), c = std::cos(qj);
    Matrix3s R;
    switch (aligned_[j]) {
      case 0: R << 1, 0, 0, 0, c, -s, 0, s, c; break;
      case 1: R << c, 0, s, 0, 1, 0, -s, 0, c; break;
      case 2: R << c, -s, 0, s, c, 0, 0, 0, 1; break;
      default: R = Eigen::AngleAxis<double>(qj, axis_[j]).toRotationMatrix();
    }
    const Transform3s liMi = placement_[j] * Transform3s(R, Vec3s::Zero());
    oMi_[j] = parent * liMi;
    joint_stamp_[j] = stamp_;
    return oMi_[j];
  }

  // The pose of object o at the placed configuration (fixed ones were placed by the constructor).
  const Transform3s& object_pose(long o) {
    const long j = object_joint_[o];
    if (j == 0 || object_stamp_[o] == stamp_) return oMg_[o];
    oMg_[o] = joint_pose(j) * object_placement_[o];
    object_stamp_[o] = stamp_;
    return oMg_[o];
  }

  double pair_distance(long k) {  // as pinocchio::computeDistance
    results_[k].clear();
    const Transform3s& a = object_pose(first_[k]);
    const Transform3s& b = object_pose(second_[k]);
    functors_[k](a, b, requests_[k], results_[k]);
    return results_[k].min_distance;
  }

  void remember(long i, const double* q, double d) {
    std::copy(q, q + nq_, &q_at_[i * nq_]);
    c_at_[i] = d > 0.0 ? share_[i] * d : -kInf;
    touching_[i] = d <= 0.0;
  }

  std::pair<long, double> compute(long i, const double* q) {
    long k_min = -1;
    double d_min = kInf;
    for (const long k : pairs_of_[i]) {
      const double d = pair_distance(k);
      if (k_min < 0 || d < d_min) k_min = k, d_min = d;
    }
    remember(i, q, d_min);
    return {k_min, d_min};
  }

  double least_distance(const std::vector<char>& groups, const double* q) {
    long k_min = -1;
    double d_min = kInf;
    for (size_t k = 0; k < first_.size(); ++k) {
      if (!groups[group_of_[k]]) continue;
      const double d = pair_distance(static_cast<long>(k));
      if (k_min < 0 || d < d_min) k_min = static_cast<long>(k), d_min = d;
    }
    if (k_min < 0) return kInf;
    if (d_min > 0.0) {
      for (size_t i = 0; i < groups.size(); ++i)
        if (groups[i]) remember(static_cast<long>(i), q, d_min);
    } else {
      remember(group_of_[k_min], q, d_min);
    }
    return d_min;
  }

  long nq_ = 0, n_env_ = 0;
  std::vector<long> parent_;
  std::vector<Transform3s> placement_;
  std::vector<Vec3s> axis_;
  std::vector<int> aligned_;
  std::vector<long> object_joint_;
  std::vector<Transform3s> object_placement_;
  std::vector<std::shared_ptr<coal::CollisionGeometry>> geometry_;
  std::vector<long> first_, second_, group_of_;
  std::vector<std::vector<long>> pairs_of_;
  std::vector<double> share_, lever_, q_at_, c_at_, lower_;
  std::vector<char> touching_;
  std::vector<char> done_;  // clearance_placed: the groups already taken
  std::vector<double> q_now_;  // the placed configuration
  unsigned long stamp_ = 0;  // counts the placements; a joint's or object's pose is current when its stamp is this
  std::vector<unsigned long> joint_stamp_, object_stamp_;
  std::vector<Transform3s> oMi_, oMg_;
  std::vector<coal::ComputeDistance> functors_;
  std::vector<coal::DistanceRequest> requests_;
  std::vector<coal::DistanceResult> results_;
};

}  // namespace

PYBIND11_MODULE(_distances, m) {
  m.doc() = "Compiled core of wsort.motion.collision (remembered-distance queries and the path walk).";
  m.attr("COAL_VERSION") = COAL_VERSION;
  py::class_<Shape>(m, "Shape", "A shape built once from its description, shared by the scenes given it")
      .def(py::init([](const py::tuple& spec) { return Shape{shape_from(spec)}; }), py::arg("spec"));
  py::class_<Distances>(m, "Distances")
      .def(py::init<IntArray, Array, Array, IntArray, Array, const py::list&, IntArray, IntArray, IntArray, Array,
                    Array, long>(),
           py::arg("joint_parent"), py::arg("joint_placement"), py::arg("joint_axis"), py::arg("object_parent"),
           py::arg("object_placement"), py::arg("shapes"), py::arg("pair_first"), py::arg("pair_second"),
           py::arg("pair_group"), py::arg("share"), py::arg("lever"), py::arg("n_env"))
      .def("clearance", &Distances::clearance, py::arg("q"))
      .def("in_collision", &Distances::in_collision, py::arg("q"))
      .def("contact", &Distances::contact, py::arg("q"))
      .def("walk", &Distances::walk, py::arg("qs"), py::arg("cum"), py::arg("floor"));
}
