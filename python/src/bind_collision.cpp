// Collision geometry (the submodule wbik.collision: shapes, pair distances, the collision model,
// URDF/SRDF loading, the pair searches) and the costs built on it (wbik.CollisionCost,
// wbik.WeightedCostSum). The searches take a Data and read its frame poses.

#include <utility>

#include "bindings.hpp"

namespace wbik::python {

namespace {

using collision::CollisionModel;
using collision::DistanceOptions;
using collision::DistanceResult;
using collision::Shape;
using collision::ShapeType;

std::string doubleRepr(double v) {
  return reprOf(py::float_(v));
}

std::string vectorRepr(const Eigen::Vector3d& v) {
  return reprOf(py::cast(v).attr("tolist")());
}

std::string shapeRepr(const Shape& s) {
  switch (s.type()) {
    case ShapeType::Sphere:
      return "Shape.sphere(" + doubleRepr(s.radius()) + ")";
    case ShapeType::Capsule:
      return "Shape.capsule(" + doubleRepr(s.radius()) + ", " + doubleRepr(2.0 * s.halfLength()) +
             ")";
    case ShapeType::Box:
      return "Shape.box(" + vectorRepr(2.0 * s.halfExtents()) + ")";
    case ShapeType::Cylinder:
      return "Shape.cylinder(" + doubleRepr(s.radius()) + ", " + doubleRepr(2.0 * s.halfLength()) +
             ")";
  }
  return "Shape(?)";
}

/// ValueError unless `data` holds the frame poses of the model `collision` was built for (the
/// searches index Data::frame_pose by the shapes' frames).
void checkFrames(const CollisionModel& collision, const Data& data) {
  if (collision.frameNames().size() != data.frame_pose.size())
    throw py::value_error("data has " + std::to_string(data.frame_pose.size()) +
                          " frames, the collision model was built for a model with " +
                          std::to_string(collision.frameNames().size()));
}

void checkShapeIndex(const CollisionModel& collision, int shape) {
  if (shape < 0 || shape >= static_cast<int>(collision.shapes().size()))
    throw py::index_error("shape index " + std::to_string(shape) + " out of range [0, " +
                          std::to_string(collision.shapes().size()) + ")");
}

/// A shape given by index or by name (unknown names raise ModelError with suggestions).
int shapeArgument(const CollisionModel& collision, const py::object& shape) {
  if (py::isinstance<py::str>(shape)) return collision.shapeIndex(shape.cast<std::string>());
  if (!py::isinstance<py::int_>(shape))
    throw py::type_error("a shape is given by its index (int) or name (str), got " +
                         std::string(py::str(py::type::handle_of(shape).attr("__name__"))));
  const int index = shape.cast<int>();
  checkShapeIndex(collision, index);
  return index;
}

/// The checks of the Cost interface, with the model check a collision cost needs: evaluated with
/// a smaller model it would read frame poses past the end of Data's array.
void checkCostArguments(const Cost& cost, const Model& model, const Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (cost.modelId() != 0 && cost.modelId() != model.id())
    throw py::value_error("the cost was made for another model than the one given");
  if (!data.isFor(model))
    throw py::value_error("data was made for another model (Data(model) sizes its buffers)");
  if (q.size() != model.nq())
    throw py::value_error("q has " + std::to_string(q.size()) +
                          " entries, the model has nq = " + std::to_string(model.nq()));
}

double checkedValue(const Cost& cost, const Model& model, const Data& data,
                    const Eigen::Ref<const Eigen::VectorXd>& q) {
  checkCostArguments(cost, model, data, q);
  return cost.value(model, data, q);
}

Eigen::VectorXd checkedGradient(const Cost& cost, const Model& model, const Data& data,
                                const Eigen::Ref<const Eigen::VectorXd>& q) {
  checkCostArguments(cost, model, data, q);
  Eigen::VectorXd g(model.nv());
  cost.gradient(model, data, q, g);
  return g;
}

std::string resultRepr(const DistanceResult& r) {
  return "DistanceResult(distance=" + doubleRepr(r.distance) + ", normal=" + vectorRepr(r.normal) +
         ", point_a=" + vectorRepr(r.point_a) + ", point_b=" + vectorRepr(r.point_b) +
         ", error_bound=" + doubleRepr(r.error_bound) + ")";
}

}  // namespace

void bindCollision(py::module_& m) {
  py::module_ c = m.def_submodule(
      "collision",
      "Collision geometry (C++ namespace wbik::collision): shapes, signed distances, the "
      "collision model of a robot and its world, URDF/SRDF loading and pair searches.");
  // `import wbik.collision` as well as `wbik.collision`.
  py::module_::import("sys").attr("modules")["wbik.collision"] = c;

  py::enum_<ShapeType>(c, "ShapeType")
      .value("SPHERE", ShapeType::Sphere)
      .value("CAPSULE", ShapeType::Capsule)
      .value("BOX", ShapeType::Box)
      .value("CYLINDER", ShapeType::Cylinder);

  py::class_<Shape>(c, "Shape",
                    "A convex primitive: a core (point, segment, box, cylinder) swept by a sphere "
                    "of radius margin. Made by the static methods; sizes finite and >= 0 "
                    "(ValueError otherwise).")
      .def_static("sphere", &Shape::sphere, py::arg("radius"))
      .def_static("capsule", &Shape::capsule, py::arg("radius"), py::arg("length"),
                  "The points within radius of the segment of length on z, centred.")
      .def_static("box", &Shape::box, py::arg("size"), "Edge lengths (x, y, z), centred.")
      .def_static("cylinder", &Shape::cylinder, py::arg("radius"), py::arg("length"),
                  "Flat-ended, along z, centred.")
      .def_property_readonly("type", &Shape::type)
      .def_property_readonly("radius", &Shape::radius)
      .def_property_readonly("half_length", &Shape::halfLength)
      .def_property_readonly("half_extents", &Shape::halfExtents, py::return_value_policy::copy)
      .def_property_readonly("margin", &Shape::margin)
      .def_property_readonly("bounding_radius", &Shape::boundingRadius)
      .def("__repr__", &shapeRepr);

  // ---- one pair ----
  py::class_<collision::GjkOptions>(c, "GjkOptions")
      .def(py::init<>())
      .def_readwrite("tolerance", &collision::GjkOptions::tolerance)
      .def_readwrite("overlap_distance", &collision::GjkOptions::overlap_distance)
      .def_readwrite("max_iterations", &collision::GjkOptions::max_iterations)
      .def("__repr__", [](const collision::GjkOptions& o) {
        return "GjkOptions(tolerance=" + doubleRepr(o.tolerance) +
               ", overlap_distance=" + doubleRepr(o.overlap_distance) +
               ", max_iterations=" + std::to_string(o.max_iterations) + ")";
      });
  py::class_<collision::PenetrationOptions>(c, "PenetrationOptions")
      .def(py::init<>())
      .def_readwrite("tolerance", &collision::PenetrationOptions::tolerance)
      .def_readwrite("max_iterations", &collision::PenetrationOptions::max_iterations)
      .def("__repr__", [](const collision::PenetrationOptions& o) {
        return "PenetrationOptions(tolerance=" + doubleRepr(o.tolerance) +
               ", max_iterations=" + std::to_string(o.max_iterations) + ")";
      });
  py::class_<DistanceOptions>(c, "DistanceOptions")
      .def(py::init<>())
      .def_readwrite("gjk", &DistanceOptions::gjk)
      .def_readwrite("penetration", &DistanceOptions::penetration)
      .def("__repr__", [](const DistanceOptions& o) {
        return "DistanceOptions(gjk=" + reprOf(py::cast(o.gjk)) +
               ", penetration=" + reprOf(py::cast(o.penetration)) + ")";
      });

  py::class_<DistanceResult>(c, "DistanceResult")
      .def(py::init<>())
      .def_readonly("distance", &DistanceResult::distance,
                    "> 0 the gap, < 0 minus the penetration depth")
      .def_readonly("normal", &DistanceResult::normal, "unit, from A toward B")
      .def_readonly("point_a", &DistanceResult::point_a)
      .def_readonly("point_b", &DistanceResult::point_b)
      .def_readonly("error_bound", &DistanceResult::error_bound)
      .def("__repr__", &resultRepr);

  c.def(
      "distance",
      [](const Shape& a, const Eigen::Isometry3d& pose_a, const Shape& b,
         const Eigen::Isometry3d& pose_b, const DistanceOptions& options) {
        return collision::distance(a, pose_a, b, pose_b, options);
      },
      py::arg("a"), py::arg("pose_a"), py::arg("b"), py::arg("pose_b"),
      py::arg("options") = DistanceOptions{},
      "Signed distance of shape a at the world pose pose_a (4x4) and b at pose_b.");

  py::class_<collision::SegmentClosestPoints>(c, "SegmentClosestPoints")
      .def_readonly("on_first", &collision::SegmentClosestPoints::on_first)
      .def_readonly("on_second", &collision::SegmentClosestPoints::on_second)
      .def_readonly("s", &collision::SegmentClosestPoints::s)
      .def_readonly("t", &collision::SegmentClosestPoints::t)
      .def("__repr__", [](const collision::SegmentClosestPoints& p) {
        return "SegmentClosestPoints(on_first=" + vectorRepr(p.on_first) +
               ", on_second=" + vectorRepr(p.on_second) + ", s=" + doubleRepr(p.s) +
               ", t=" + doubleRepr(p.t) + ")";
      });
  c.def("segment_closest_points", &collision::segmentClosestPoints, py::arg("p1"), py::arg("q1"),
        py::arg("p2"), py::arg("q2"),
        "Minimises |p1 + s (q1 - p1) - p2 - t (q2 - p2)| over s, t in [0, 1].");

  // ---- the collision model ----
  py::class_<collision::GeometryObject>(c, "GeometryObject")
      .def_readonly("name", &collision::GeometryObject::name)
      .def_readonly("frame", &collision::GeometryObject::frame, "-1 for a world obstacle")
      .def_readonly("placement", &collision::GeometryObject::placement,
                    "in the frame (an obstacle: its world pose)")
      .def_readonly("shape", &collision::GeometryObject::shape)
      .def("__repr__", [](const collision::GeometryObject& g) {
        return "GeometryObject(name=" + reprOf(py::cast(g.name)) +
               ", frame=" + std::to_string(g.frame) + ", shape=" + shapeRepr(g.shape) + ")";
      });

  py::class_<collision::CollisionPair>(c, "CollisionPair")
      .def_readonly("first", &collision::CollisionPair::first)
      .def_readonly("second", &collision::CollisionPair::second)
      .def("__repr__", [](const collision::CollisionPair& p) {
        return "CollisionPair(" + std::to_string(p.first) + ", " + std::to_string(p.second) + ")";
      });

  py::class_<collision::ShapeGroup>(c, "ShapeGroup")
      .def_readonly("frame", &collision::ShapeGroup::frame)
      .def_readonly("center", &collision::ShapeGroup::center)
      .def_readonly("radius", &collision::ShapeGroup::radius)
      .def_readonly("shapes", &collision::ShapeGroup::shapes)
      .def("__repr__", [](const collision::ShapeGroup& g) {
        return "ShapeGroup(frame=" + std::to_string(g.frame) + ", center=" + vectorRepr(g.center) +
               ", radius=" + doubleRepr(g.radius) + ", shapes=" + reprOf(py::cast(g.shapes)) + ")";
      });

  py::class_<collision::GroupPair>(c, "GroupPair")
      .def_readonly("first_group", &collision::GroupPair::first_group)
      .def_readonly("second_group", &collision::GroupPair::second_group)
      .def_readonly("begin", &collision::GroupPair::begin)
      .def_readonly("end", &collision::GroupPair::end)
      .def("__repr__", [](const collision::GroupPair& p) {
        return "GroupPair(first_group=" + std::to_string(p.first_group) +
               ", second_group=" + std::to_string(p.second_group) +
               ", begin=" + std::to_string(p.begin) + ", end=" + std::to_string(p.end) + ")";
      });

  py::class_<collision::SkippedGeometry>(c, "SkippedGeometry")
      .def_readonly("link", &collision::SkippedGeometry::link)
      .def_readonly("reason", &collision::SkippedGeometry::reason)
      .def("__repr__", [](const collision::SkippedGeometry& s) {
        return "SkippedGeometry(link=" + reprOf(py::cast(s.link)) +
               ", reason=" + reprOf(py::cast(s.reason)) + ")";
      });

  py::class_<CollisionModel>(c, "CollisionModel")
      .def(py::init<const Model&>(), py::arg("model"),
           "No shapes yet; the model's frame names and topology are copied.")
      .def("add_shape", &CollisionModel::addShape, py::arg("name"), py::arg("frame"),
           py::arg("shape"), py::arg("placement") = Eigen::Isometry3d::Identity(),
           "A shape fixed to a frame at placement (4x4) in it; returns its index.")
      .def("add_obstacle", &CollisionModel::addObstacle, py::arg("name"), py::arg("shape"),
           py::arg("pose"), "A world obstacle at pose (4x4); returns its index.")
      .def(
          "set_obstacle_pose",
          [](CollisionModel& collision, const py::object& shape, const Eigen::Isometry3d& pose) {
            return collision.setObstaclePose(shapeArgument(collision, shape), pose);
          },
          py::arg("shape"), py::arg("pose"),
          "Moves an obstacle (index or name); False, and nothing changed, if it is not one.")
      .def("exclude_frame_pair", &CollisionModel::excludeFramePair, py::arg("frame_a"),
           py::arg("frame_b"))
      .def("exclude_shape_pair", &CollisionModel::excludeShapePair, py::arg("shape_a"),
           py::arg("shape_b"))
      .def_property_readonly("shapes", &CollisionModel::shapes, py::return_value_policy::copy)
      .def("shape_index", &CollisionModel::shapeIndex, py::arg("name"))
      .def_property_readonly("pairs", &CollisionModel::pairs, py::return_value_policy::copy)
      .def_property_readonly("groups", &CollisionModel::groups, py::return_value_policy::copy)
      .def_property_readonly("group_pairs", &CollisionModel::groupPairs,
                             py::return_value_policy::copy)
      .def("frames_with_shapes", &CollisionModel::framesWithShapes)
      .def_property_readonly("skipped_geometry", &CollisionModel::skippedGeometry,
                             py::return_value_policy::copy)
      .def("links_without_shapes", &CollisionModel::linksWithoutShapes)
      .def("summary", &CollisionModel::summary)
      .def("frame_names", &CollisionModel::frameNames, "As Model.frame_names().")
      .def(
          "shape_pose",
          [](const CollisionModel& collision, const py::object& shape, const Data& data) {
            checkFrames(collision, data);
            const int i = shapeArgument(collision, shape);
            return collision::shapePose(collision.shapes()[static_cast<std::size_t>(i)],
                                        data.frame_pose);
          },
          py::arg("shape"), py::arg("data"),
          "World pose (4x4) of a shape (index or name) at data's forward kinematics.")
      .def("__repr__", [](const CollisionModel& collision) {
        return "CollisionModel(" + reprOf(py::cast(collision.summary())) + ")";
      });

  c.def("load_urdf_collision_file", &collision::loadUrdfCollisionFile, py::arg("model"),
        py::arg("urdf_path"),
        "The <collision> primitives of a URDF file, fixed to model's link frames; meshes are "
        "listed in skipped_geometry. ModelError names the file and element.");
  c.def("load_urdf_collision_string", &collision::loadUrdfCollisionString, py::arg("model"),
        py::arg("urdf_xml"));
  c.def("apply_srdf_file", &collision::applySrdfFile, py::arg("collision"), py::arg("srdf_path"),
        "Excludes every <disable_collisions> pair of an SRDF file.");
  c.def("apply_srdf_string", &collision::applySrdfString, py::arg("collision"),
        py::arg("srdf_xml"));

  // ---- pair searches at a configuration ----
  // They keep the GIL: a CollisionModel can grow from Python (add_shape), which another thread
  // must not do while a search walks its arrays. For the same reason visit() is called after the
  // search, so that it may change the model it visits.
  c.def(
      "for_each_pair_closer_than",
      [](const CollisionModel& collision, const Data& data, double cutoff,
         const py::function& visit, bool broad_phase, const DistanceOptions& options) {
        checkFrames(collision, data);
        std::vector<std::pair<int, DistanceResult>> found;
        const int checked = collision::forEachPairCloserThan(
            collision, data.frame_pose, cutoff,
            [&](int pair, const DistanceResult& r) { found.emplace_back(pair, r); }, broad_phase,
            options);
        for (const auto& [pair, result] : found)
          visit(pair, result);
        return checked;
      },
      py::arg("collision"), py::arg("data"), py::arg("cutoff"), py::arg("visit"),
      py::arg("broad_phase") = true, py::arg("options") = DistanceOptions{},
      "Calls visit(pair_index, DistanceResult) for every pair closer than cutoff at data's frame "
      "poses; returns how many pair distances were computed.");
  c.def(
      "pairs_closer_than",
      [](const CollisionModel& collision, const Data& data, double cutoff, bool broad_phase,
         const DistanceOptions& options) {
        checkFrames(collision, data);
        std::vector<std::pair<int, DistanceResult>> found;
        collision::forEachPairCloserThan(
            collision, data.frame_pose, cutoff,
            [&](int pair, const DistanceResult& r) { found.emplace_back(pair, r); }, broad_phase,
            options);
        return found;
      },
      py::arg("collision"), py::arg("data"), py::arg("cutoff"), py::arg("broad_phase") = true,
      py::arg("options") = DistanceOptions{},
      "[(pair_index, DistanceResult), ...] for the pairs closer than cutoff.");

  py::class_<collision::ClosestPair>(c, "ClosestPair")
      .def_readonly("pair", &collision::ClosestPair::pair, "-1 when there are no pairs")
      .def_readonly("result", &collision::ClosestPair::result)
      .def_readonly("checked", &collision::ClosestPair::checked, "pair distances computed")
      .def("__repr__", [](const collision::ClosestPair& p) {
        return "ClosestPair(pair=" + std::to_string(p.pair) + ", result=" + resultRepr(p.result) +
               ", checked=" + std::to_string(p.checked) + ")";
      });
  c.def(
      "closest_pair",
      [](const CollisionModel& collision, const Data& data, bool broad_phase,
         const DistanceOptions& options) {
        checkFrames(collision, data);
        return collision::closestPair(collision, data.frame_pose, broad_phase, options);
      },
      py::arg("collision"), py::arg("data"), py::arg("broad_phase") = true,
      py::arg("options") = DistanceOptions{},
      "The pair with the least signed distance at data's frame poses.");

  // ---- costs ----
  py::class_<CollisionCost, Cost>(m, "CollisionCost")
      .def(py::init<const Model&, CollisionModel, double, double>(), py::arg("model"),
           py::arg("collision"), py::arg("safety_distance"), py::arg("weight") = 1.0,
           "H = weight * sum over pairs closer than safety_distance of 1/2 ((d_s - d) / d_s)^2. "
           "The collision model is copied: later changes to it do not reach the cost.")
      .def("value", &checkedValue, py::arg("model"), py::arg("data"), py::arg("q"),
           "H at data's forward kinematics")
      .def("gradient", &checkedGradient, py::arg("model"), py::arg("data"), py::arg("q"),
           "(dH/dq)^T, nv entries")
      .def_property_readonly("collision_model", &CollisionCost::collisionModel,
                             py::return_value_policy::copy,
                             "A copy of the cost's collision model; move obstacles with "
                             "set_obstacle_pose.")
      .def(
          "set_obstacle_pose",
          [](CollisionCost& cost, const py::object& shape, const Eigen::Isometry3d& pose) {
            return cost.setObstaclePose(shapeArgument(cost.collisionModel(), shape), pose);
          },
          py::arg("shape"), py::arg("pose"),
          "Moves an obstacle (index or name) between steps; False if it is not an obstacle.")
      .def_property_readonly("safety_distance", &CollisionCost::safetyDistance)
      .def_property_readonly("weight", &CollisionCost::weight)
      .def("__repr__", [](const CollisionCost& cost) {
        return "CollisionCost(safety_distance=" + doubleRepr(cost.safetyDistance()) +
               ", weight=" + doubleRepr(cost.weight()) + ", " +
               std::to_string(cost.collisionModel().pairs().size()) + " pairs)";
      });

  // ---- hard distance constraints ----
  py::class_<CollisionConstraintOptions>(m, "CollisionConstraintOptions")
      .def(py::init<>())
      .def_readwrite("safety_distance", &CollisionConstraintOptions::safety_distance,
                     "d_s [m, >= 0]: the distance kept between every checked pair")
      .def_readwrite("influence_distance", &CollisionConstraintOptions::influence_distance,
                     "d_i [m, > d_s]: pairs closer than this are constrained")
      .def_readwrite("approach_speed", &CollisionConstraintOptions::approach_speed,
                     "xi [m/s, > 0]: the approach speed allowed at d_i")
      .def_readwrite("max_pairs", &CollisionConstraintOptions::max_pairs,
                     "the closest pairs constrained per step at most (fixed at set-up)");
  py::class_<CollisionConstraint>(m, "CollisionConstraint")
      .def(py::init<const Model&, CollisionModel, CollisionConstraintOptions>(), py::arg("model"),
           py::arg("collision"), py::arg("options") = CollisionConstraintOptions{},
           "The velocity damper d_dot >= -xi (d - d_s) / (d_i - d_s) for every pair closer than "
           "d_i, held above every task by Solver.set_collision_constraint. The collision model is "
           "copied. ValueError for bad options.")
      .def_static("velocity_bound", &CollisionConstraint::velocityBound, py::arg("distance"),
                  py::arg("dt"), py::arg("options"),
                  "The damper's lower bound on d_dot for a pair at `distance`, step dt")
      .def(
          "update",
          [](CollisionConstraint& c, const Model& model, const Data& data, double dt) {
            if (c.modelId() != model.id())
              throw py::value_error("the constraint was made for another model");
            checkFrames(c.collisionModel(), data);
            if (!(dt > 0.0) || !std::isfinite(dt))
              throw py::value_error("dt must be a positive finite number");
            return c.update(model, data, dt);
          },
          py::arg("model"), py::arg("data"), py::arg("dt"),
          "The rows at data's forward kinematics (the solver calls this in every step); "
          "returns how many.")
      .def_property_readonly("rows", &CollisionConstraint::rows)
      .def(
          "pair",
          [](const CollisionConstraint& c, int k) {
            if (k < 0 || k >= c.rows()) throw py::index_error("row out of range");
            return c.pair(k);
          },
          py::arg("row"), "The row's pair (an index into collision_model.pairs)")
      .def(
          "distance",
          [](const CollisionConstraint& c, int k) {
            if (k < 0 || k >= c.rows()) throw py::index_error("row out of range");
            return c.distance(k);
          },
          py::arg("row"))
      .def(
          "gradient",
          [](const CollisionConstraint& c, int k) {
            if (k < 0 || k >= c.rows()) throw py::index_error("row out of range");
            return Eigen::VectorXd(c.gradient(k));
          },
          py::arg("row"), "(dd/dq)^T of the row's pair, nv entries")
      .def(
          "bound",
          [](const CollisionConstraint& c, int k) {
            if (k < 0 || k >= c.rows()) throw py::index_error("row out of range");
            return c.bound(k);
          },
          py::arg("row"), "the row's constraint is gradient . qdot >= bound")
      .def_property_readonly("closest_row", &CollisionConstraint::closestRow,
                             "-1 when no pair is within d_i")
      .def_property_readonly("options", &CollisionConstraint::options,
                             py::return_value_policy::copy)
      .def_property_readonly("collision_model", &CollisionConstraint::collisionModel,
                             py::return_value_policy::copy)
      .def(
          "set_obstacle_pose",
          [](CollisionConstraint& c, const py::object& shape, const Eigen::Isometry3d& pose) {
            return c.setObstaclePose(shapeArgument(c.collisionModel(), shape), pose);
          },
          py::arg("shape"), py::arg("pose"),
          "Moves an obstacle (index or name) between steps; False if it is not an obstacle.")
      .def(
          "set_obstacle_velocity",
          [](CollisionConstraint& c, const py::object& shape, const Eigen::Vector3d& linear,
             const Eigen::Vector3d& angular) {
            return c.setObstacleVelocity(shapeArgument(c.collisionModel(), shape), linear, angular);
          },
          py::arg("shape"), py::arg("linear"), py::arg("angular") = Eigen::Vector3d::Zero(),
          "An obstacle's world velocity (angular about its origin), so that the rows make up for "
          "its own approach; False if it is not an obstacle or not finite.")
      .def("__repr__", [](const CollisionConstraint& c) {
        const auto& o = c.options();
        return "CollisionConstraint(safety_distance=" + doubleRepr(o.safety_distance) +
               ", influence_distance=" + doubleRepr(o.influence_distance) +
               ", approach_speed=" + doubleRepr(o.approach_speed) +
               ", max_pairs=" + std::to_string(o.max_pairs) + ", " +
               std::to_string(c.collisionModel().pairs().size()) + " pairs)";
      });

  py::class_<PyWeightedCostSum, Cost>(m, "WeightedCostSum")
      .def(py::init<const Model&>(), py::arg("model"))
      .def(
          "add",
          [](PyWeightedCostSum& sum, const Cost& cost, double weight) -> PyWeightedCostSum& {
            const auto* as_sum = dynamic_cast<const PyWeightedCostSum*>(&cost);
            if (&cost == &sum || (as_sum && as_sum->contains(&sum)))
              throw py::value_error("WeightedCostSum.add: a sum cannot contain itself");
            if (sum.in_solver)
              throw py::value_error(
                  "WeightedCostSum.add: the sum is already a solver's cost, whose kinematic "
                  "subset holds only the frames its terms read then; add the terms first");
            sum.add(cost, weight);
            sum.terms.push_back(&cost);
            return sum;
          },
          py::arg("cost"), py::arg("weight") = 1.0, py::keep_alive<1, 2>(),
          py::return_value_policy::reference,
          "Adds weight * cost (weight finite, >= 0; a cost of the same model, ModelError "
          "otherwise) and returns the sum, so that calls chain. The sum keeps the cost alive.")
      .def("__len__", [](const PyWeightedCostSum& sum) { return sum.size(); })
      .def_property_readonly("size", [](const PyWeightedCostSum& sum) { return sum.size(); })
      .def("value", &checkedValue, py::arg("model"), py::arg("data"), py::arg("q"))
      .def("gradient", &checkedGradient, py::arg("model"), py::arg("data"), py::arg("q"))
      .def("__repr__", [](const PyWeightedCostSum& sum) {
        return "WeightedCostSum(" + std::to_string(sum.size()) + " terms)";
      });
}

}  // namespace wbik::python
