/// include/dwell/regions/: feedback regions F (membership Region, ShapedRegion: ball/disc, convex polygon,
/// union; the membership-only camera field of view of a landmark over the pose).
/// Every map returns fresh numpy arrays; (x_b, x_b_dot) and (x_eps, x_eps_dot)
/// come back as tuples.

#include <fmt/format.h>

#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "common.hpp"
#include "fields.hpp"
#include "dwell/math/validate.hpp"
#include "dwell/regions/ball.hpp"
#include "dwell/regions/field_of_view.hpp"
#include "dwell/regions/polygon.hpp"
#include "dwell/regions/region.hpp"
#include "dwell/regions/union.hpp"

namespace dwell::python {

using namespace pybind11::literals;

constexpr const char* kRegionsWhose = "region's";

void InitRegions(py::module_& m) {
  using namespace dwell::regions;

  py::class_<Ball>(m, "Ball", "A ball in the region's constrained components: center (state space), radius.")
      .def_readonly("center", &Ball::center)
      .def_readonly("radius", &Ball::radius)
      .def("__repr__", [](const Ball& b) {
        return "Ball(center=" + std::string(py::repr(py::cast(b.center))) + ", radius=" + std::to_string(b.radius) + ")";
      });

  py::class_<Region, std::shared_ptr<Region>>(
      m, "Region",
      "Where the agent gets state feedback (Sections 3.2, 4.2): membership only. Witness w(x) < 0 inside,\n"
      "0 on the boundary, > 0 outside. ShapedRegion adds the planning geometry.")
      .def_property_readonly("dim", &Region::dim, "state dimension n")
      .def(
          "witness",
          [](const Region& r, const Vec& x) {
            RequireDim("x", x, r.dim(), kRegionsWhose);
            return r.Witness(x);
          },
          "x"_a, "Continuous witness w(x) (a signed distance where cheap).")
      .def("witness_lipschitz", &Region::WitnessLipschitz,
           "L with |w(x) - w(y)| <= L |x - y| (1 for a signed distance; inf when unknown).")
      .def(
          "contains",
          [](const Region& r, const Vec& x) {
            RequireDim("x", x, r.dim(), kRegionsWhose);
            return r.Contains(x);
          },
          "x"_a, "x in F iff witness(x) <= 0 (F is closed).")
      .def("describe", &Region::Describe)
      .def("__repr__", [](const Region& r) { return "<Region " + r.Describe() + ">"; });

  py::class_<ShapedRegion, Region, std::shared_ptr<ShapedRegion>>(
      m, "ShapedRegion",
      "A Region a switching trajectory can plan against (Sections 3.5, 4.4): boundary projection x_b,\n"
      "cushion x_eps = x_b + Phi (4-16), inscribed ball.")
      .def(
          "project_to_boundary",
          [](const ShapedRegion& r, const Vec& x, const std::optional<Vec>& x_dot) {
            RequireDim("x", x, r.dim(), kRegionsWhose);
            const Vec v = x_dot ? *x_dot : Vec::Zero(r.dim());
            RequireDim("x_dot", v, r.dim(), kRegionsWhose);
            Vec x_b(r.dim()), x_b_dot(r.dim());
            r.ProjectToBoundary(x, v, x_b, x_b_dot);
            return std::make_tuple(x_b, x_b_dot);
          },
          "x"_a, "x_dot"_a = py::none(),
          "(x_b, x_b_dot): closest point on the boundary (Sections 3.5, 4.4) and x_b_dot = (dx_b/dx) x_dot.")
      .def(
          "cushion",
          [](const ShapedRegion& r, const Vec& x_b, const std::optional<Vec>& x_b_dot, double depth) {
            RequireDim("x_b", x_b, r.dim(), kRegionsWhose);
            const Vec v = x_b_dot ? *x_b_dot : Vec::Zero(r.dim());
            RequireDim("x_b_dot", v, r.dim(), kRegionsWhose);
            Vec x_eps(r.dim()), x_eps_dot(r.dim());
            r.Cushion(x_b, v, depth, x_eps, x_eps_dot);
            return std::make_tuple(x_eps, x_eps_dot);
          },
          "x_b"_a, "x_b_dot"_a = py::none(), "depth"_a = 0.0,
          "(x_eps, x_eps_dot): cushion x_eps = x_b + Phi pointing into F (4-16); depth clamped to\n"
          "[0, max_cushion_depth()].")
      .def("inscribed_ball", &ShapedRegion::InscribedBall, "Largest ball inside F (in the constrained components).")
      .def("max_cushion_depth", &ShapedRegion::MaxCushionDepth,
           "Largest depth for which the ball of that radius around every cushion point lies in F.");

  py::class_<BallRegion, ShapedRegion, std::shared_ptr<BallRegion>>(
      m, "BallRegion", "F = {x : |P x - c| <= r}: interval, disc or ball in the chosen components (Sections 3.6, 4.6).")
      .def(py::init<int, std::vector<int>, const Vec&, double>(), "dim"_a, "components"_a, "center"_a, "radius"_a,
           "dim: state dimension; components: constrained indices (e.g. [0, 1]); center: one entry per\n"
           "component; radius > 0 (m). ValueError naming the parameter otherwise.")
      .def_property_readonly("components", &BallRegion::components)
      .def_property_readonly("center", &BallRegion::center)
      .def_property_readonly("radius", &BallRegion::radius);

  py::class_<PolygonRegion, ShapedRegion, std::shared_ptr<PolygonRegion>>(
      m, "PolygonRegion", "A strictly convex polygon in two components of the state (stored counter-clockwise).")
      .def(py::init([](int dim, std::array<int, 2> components, const std::vector<std::array<double, 2>>& vertices) {
             std::vector<Eigen::Vector2d> v;
             v.reserve(vertices.size());
             for (const auto& p : vertices) v.emplace_back(p[0], p[1]);
             return std::make_shared<PolygonRegion>(dim, components, std::move(v));
           }),
           "dim"_a, "components"_a, "vertices"_a,
           "vertices: 3..64 points [[x, y], ...] (or an (m, 2) array) in either orientation.")
      .def_property_readonly("components", &PolygonRegion::components)
      .def_property_readonly("vertices",
                             [](const PolygonRegion& p) {
                               py::array_t<double> out({static_cast<py::ssize_t>(p.vertices().size()), py::ssize_t{2}});
                               auto w = out.mutable_unchecked<2>();
                               for (std::size_t i = 0; i < p.vertices().size(); ++i) {
                                 w(static_cast<py::ssize_t>(i), 0) = p.vertices()[i].x();
                                 w(static_cast<py::ssize_t>(i), 1) = p.vertices()[i].y();
                               }
                               return out;
                             },
                             "(m, 2) array, counter-clockwise");

  py::class_<FieldOfViewConfig> fov_config(
      m, "FieldOfViewConfig",
      "A camera's field of view of a landmark (Sections 2.2, 2.4): landmark (l_x, l_y), camera axis offset,\n"
      "FULL viewing angle phi in (0, 2 pi) (seen within +-phi/2; Section 2.4's pi/3 read as +-pi/6), optional\n"
      "range [min_range_m, max_range_m] (0: none).");
  DefFields(fov_config);
  fov_config.def("validate", &FieldOfViewConfig::Validate, "InvalidParameter naming the field, value and rule.");

  py::class_<FieldOfViewRegion, Region, std::shared_ptr<FieldOfViewRegion>>(
      m, "FieldOfViewRegion",
      "The landmark is visible from the pose q = (x, y, theta) (theta unwrapped): membership only, dim 3.\n"
      "w = max(bearing error - phi/2, relative range excesses); see include/dwell/regions/field_of_view.hpp.")
      .def(py::init<const FieldOfViewConfig&>(), "config"_a = FieldOfViewConfig{})
      .def(py::init([config_type = py::object(fov_config)](const py::kwargs& kwargs) {
             py::object config = config_type(**kwargs);
             return std::make_shared<FieldOfViewRegion>(config.cast<FieldOfViewConfig>());
           }),
           "FieldOfViewRegion(**FieldOfViewConfig fields), e.g. FieldOfViewRegion(landmark_x_m=1.5).")
      .def_property_readonly("config", &FieldOfViewRegion::config)
      .def(
          "bearing_error",
          [](const FieldOfViewRegion& r, const Vec& q) {
            RequireDim("q", q, 3, kRegionsWhose);
            return r.BearingError(q);
          },
          "q"_a, "Angle in [0, pi] between the landmark's bearing and the camera axis theta + theta_cam (rad).");

  // One helper per kind over UnionOf<Member>: members and deepest_member are the same code for both.
  const auto union_members = [](const auto& u) {
    std::vector<std::shared_ptr<Region>> out;
    for (const auto& r : u.members()) out.push_back(std::const_pointer_cast<Region>(RegionPtr(r)));
    return out;
  };
  const auto deepest_member = [](const auto& u, const Vec& x) {
    RequireDim("x", x, u.dim(), kRegionsWhose);
    return u.DeepestMember(x);
  };

  py::class_<UnionRegion, ShapedRegion, std::shared_ptr<UnionRegion>>(
      m, "UnionRegion", "F = F_1 u ... u F_m of shaped regions over the same state space, itself shaped (exact outside F,\n"
      "conservative inside). A union with a membership-only member is a MembershipUnion.")
      .def(py::init([](const std::vector<std::shared_ptr<Region>>& members) {
             std::vector<ShapedRegionPtr> shaped;
             for (std::size_t k = 0; k < members.size(); ++k) {
               auto as_shaped = std::dynamic_pointer_cast<const ShapedRegion>(RegionPtr(members[k]));
               if (members[k] && !as_shaped) {
                 dwell::detail::Fail("UnionRegion", fmt::format("members[{}]", k), members[k]->Describe(),
                                     "a shaped region (ball, polygon or a union of those); use MembershipUnion "
                                     "for membership-only members");
               }
               shaped.push_back(std::move(as_shaped));
             }
             return std::make_shared<UnionRegion>(std::move(shaped));
           }),
           "members"_a)
      .def_property_readonly("members", [union_members](const UnionRegion& u) { return union_members(u); })
      .def("deepest_member", [deepest_member](const UnionRegion& u, const Vec& x) { return deepest_member(u, x); },
           "x"_a, "Index of the member with the smallest witness at x.");

  py::class_<MembershipUnion, Region, std::shared_ptr<MembershipUnion>>(
      m, "MembershipUnion", "F = F_1 u ... u F_m of any regions over the same state space: membership only.")
      .def(py::init([](const std::vector<std::shared_ptr<Region>>& members) {
             return std::make_shared<MembershipUnion>(std::vector<RegionPtr>(members.begin(), members.end()));
           }),
           "members"_a)
      .def_property_readonly("members", [union_members](const MembershipUnion& u) { return union_members(u); })
      .def("deepest_member", [deepest_member](const MembershipUnion& u, const Vec& x) { return deepest_member(u, x); },
           "x"_a, "Index of the member with the smallest witness at x.");
}

}  // namespace dwell::python
