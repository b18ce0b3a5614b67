"""wbik.collision and the collision costs: distances against closed forms written here, the
collision model's pairs and searches against brute force, URDF/SRDF loading, CollisionCost and
WeightedCostSum against their formulas and central differences, lifetimes, and closed-loop solves
that keep a clearance."""

import gc
import importlib.util
import math

import numpy as np
import pytest

import wbik
import wbik.collision as wc
from conftest import ASIMO, SHARED_URDF_DIR, SOURCE_DIR, central_difference

RNG = np.random.default_rng(20)


def pose(rotation=None, translation=(0.0, 0.0, 0.0)):
    T = np.eye(4)
    if rotation is not None:
        T[:3, :3] = rotation
    T[:3, 3] = translation
    return T


def random_rotation():
    axis = RNG.normal(size=3)
    return wbik.axis_rotation(axis / np.linalg.norm(axis), RNG.uniform(-math.pi, math.pi))


def segment_distance(p1, q1, p2, q2):
    """Least |p1 + s (q1 - p1) - p2 - t (q2 - p2)| over [0, 1]^2: the convex quadratic's minimum
    is the interior stationary point or the minimum on one of the four edges."""
    u, v, r = q1 - p1, q2 - p2, p1 - p2

    def gap(s, t):
        return np.linalg.norm(r + s * u - t * v)

    def clamp(x):
        return min(1.0, max(0.0, x))

    candidates = []
    A = np.array([[u @ u, -u @ v], [-u @ v, v @ v]])
    if abs(np.linalg.det(A)) > 1e-14:
        s, t = np.linalg.solve(A, [-u @ r, v @ r])
        if 0.0 <= s <= 1.0 and 0.0 <= t <= 1.0:
            candidates.append(gap(s, t))
    for s in (0.0, 1.0):
        t = clamp((v @ (r + s * u)) / (v @ v)) if v @ v > 0 else 0.0
        candidates.append(gap(s, t))
    for t in (0.0, 1.0):
        s = clamp(-(u @ (r - t * v)) / (u @ u)) if u @ u > 0 else 0.0
        candidates.append(gap(s, t))
    return min(candidates)


def capsule_ends(T, length):
    half = 0.5 * length * T[:3, 2]
    return T[:3, 3] - half, T[:3, 3] + half


# ---- shapes and one pair ----

def test_shapes():
    s = wc.Shape.sphere(0.1)
    assert s.type == wc.ShapeType.SPHERE and s.radius == 0.1 and s.margin == 0.1
    c = wc.Shape.capsule(0.05, 0.4)
    assert c.half_length == pytest.approx(0.2) and c.bounding_radius == pytest.approx(0.25)
    b = wc.Shape.box([0.2, 0.4, 0.6])
    np.testing.assert_allclose(b.half_extents, [0.1, 0.2, 0.3])
    assert b.margin == 0.0 and b.bounding_radius == pytest.approx(math.sqrt(0.14))
    y = wc.Shape.cylinder(0.1, 0.3)
    assert y.type == wc.ShapeType.CYLINDER and y.bounding_radius == pytest.approx(math.hypot(0.1, 0.15))
    assert repr(c) == "Shape.capsule(0.05, 0.4)" and repr(b) == "Shape.box([0.2, 0.4, 0.6])"
    for bad in (lambda: wc.Shape.sphere(-1.0), lambda: wc.Shape.capsule(0.1, math.nan),
                lambda: wc.Shape.box([1.0, -1.0, 1.0])):
        with pytest.raises(ValueError, match="finite and >= 0"):
            bad()


def test_sphere_pairs_against_the_closed_form():
    for _ in range(50):
        ra, rb = RNG.uniform(0.01, 0.3, size=2)
        ca, cb = RNG.uniform(-0.4, 0.4, size=(2, 3))
        r = wc.distance(wc.Shape.sphere(ra), pose(random_rotation(), ca), wc.Shape.sphere(rb),
                        pose(random_rotation(), cb))
        n = (cb - ca) / np.linalg.norm(cb - ca)
        assert r.distance == pytest.approx(np.linalg.norm(cb - ca) - ra - rb, abs=1e-14)
        np.testing.assert_allclose(r.normal, n, atol=1e-12)
        np.testing.assert_allclose(r.point_a, ca + ra * n, atol=1e-12)
        np.testing.assert_allclose(r.point_b, cb - rb * n, atol=1e-12)
        assert r.error_bound == 0.0
        assert r.distance == pytest.approx(r.normal @ (r.point_b - r.point_a), abs=1e-12)


def test_capsule_pairs_against_segment_minimisation():
    overlapping = 0
    for _ in range(200):
        ra, rb = RNG.uniform(0.01, 0.15, size=2)
        la, lb = RNG.uniform(0.0, 0.5, size=2)
        Ta = pose(random_rotation(), RNG.uniform(-0.3, 0.3, size=3))
        Tb = pose(random_rotation(), RNG.uniform(-0.3, 0.3, size=3))
        r = wc.distance(wc.Shape.capsule(ra, la), Ta, wc.Shape.capsule(rb, lb), Tb)
        core = segment_distance(*capsule_ends(Ta, la), *capsule_ends(Tb, lb))
        assert r.distance == pytest.approx(core - ra - rb, abs=1e-12)
        overlapping += r.distance < 0
        ends = capsule_ends(Ta, la) + capsule_ends(Tb, lb)
        c = wc.segment_closest_points(*ends)
        assert np.linalg.norm(c.on_second - c.on_first) == pytest.approx(core, abs=1e-12)
        assert 0.0 <= c.s <= 1.0 and 0.0 <= c.t <= 1.0
    assert 20 < overlapping < 180  # both regimes were exercised


def test_boxes_and_cylinders_against_closed_forms():
    # Axis-aligned boxes apart: the gap per axis, combined.
    for _ in range(50):
        sa, sb = RNG.uniform(0.05, 0.4, size=(2, 3))
        ca, cb = RNG.uniform(-0.6, 0.6, size=(2, 3))
        gaps = np.maximum(0.0, np.abs(cb - ca) - 0.5 * (sa + sb))
        if not gaps.any():
            continue
        r = wc.distance(wc.Shape.box(sa), pose(None, ca), wc.Shape.box(sb), pose(None, cb))
        assert r.distance == pytest.approx(np.linalg.norm(gaps), abs=1e-8)
        assert r.error_bound <= 1e-8
    # A sphere against a rotated box: the distance of its centre to the box, minus the radius.
    for _ in range(50):
        size, R = RNG.uniform(0.1, 0.5, size=3), random_rotation()
        centre = RNG.uniform(-0.8, 0.8, size=3)
        local = R.T @ centre
        outside = np.linalg.norm(local - np.clip(local, -0.5 * size, 0.5 * size))
        if outside < 0.05:
            continue
        r = wc.distance(wc.Shape.box(size), pose(R), wc.Shape.sphere(0.04), pose(None, centre))
        assert r.distance == pytest.approx(outside - 0.04, abs=1e-8)
    # Coaxial cylinders one above the other, and side by side (parallel axes).
    cyl = wc.Shape.cylinder(0.1, 0.4)
    assert wc.distance(cyl, pose(), cyl, pose(None, [0, 0, 0.5])).distance == pytest.approx(
        0.1, abs=1e-8)
    assert wc.distance(cyl, pose(), cyl, pose(None, [0.3, 0, 0.1])).distance == pytest.approx(
        0.1, abs=1e-8)
    # Overlapping boxes: the depth of the shallowest axis (a negative distance).
    r = wc.distance(wc.Shape.box([1, 1, 1]), pose(), wc.Shape.box([1, 1, 1]), pose(None, [0.9, 0.2, 0]))
    assert r.distance == pytest.approx(-0.1, abs=1e-8)
    np.testing.assert_allclose(r.normal, [1, 0, 0], atol=1e-6)
    options = wc.DistanceOptions()
    options.gjk.tolerance = 1e-6
    options.penetration.max_iterations = 50
    assert options.gjk.max_iterations == 128
    far = wc.distance(cyl, pose(), wc.Shape.box([0.2, 0.2, 0.2]), pose(None, [1, 0, 0]), options)
    assert far.distance == pytest.approx(0.8, abs=1e-6)
    assert "DistanceResult(distance=" in repr(far)
    assert repr(options) == ("DistanceOptions(gjk=GjkOptions(tolerance=1e-06, overlap_distance="
                             "1e-10, max_iterations=128), penetration=PenetrationOptions("
                             "tolerance=1e-09, max_iterations=50))")


# ---- the collision model ----

def arm_collision_model(arm):
    c = wc.CollisionModel(arm)
    c.add_shape("upper", "upper", wc.Shape.capsule(0.04, 0.3), pose(None, [0, 0, 0.2]))
    c.add_shape("fore", "fore", wc.Shape.capsule(0.035, 0.25), pose(None, [0, 0, 0.15]))
    c.add_shape("hand", "hand", wc.Shape.sphere(0.05), pose(None, [0, 0, 0.05]))
    c.add_shape("finger", "slider", wc.Shape.capsule(0.02, 0.1))
    c.add_shape("base", "base", wc.Shape.sphere(0.08))
    ball = c.add_obstacle("ball", wc.Shape.sphere(0.1), pose(None, [0.3, 0.1, 0.6]))
    return c, ball


def brute_force_distances(c, data):
    """Every checked pair's distance from the frame poses, in closed form (spheres, capsules)."""
    out = []
    for pair in c.pairs:
        ends, radii = [], []
        for i in (pair.first, pair.second):
            g = c.shapes[i]
            T = g.placement if g.frame < 0 else data.frame_pose[g.frame] @ g.placement
            ends += capsule_ends(T, 2.0 * g.shape.half_length)
            radii.append(g.shape.radius)
        out.append(segment_distance(*ends) - sum(radii))
    return np.array(out)


def test_collision_model_pairs_and_searches(arm):
    c, ball = arm_collision_model(arm)
    names = [g.name for g in c.shapes]
    assert names == ["upper", "fore", "hand", "finger", "base", "ball"]
    assert c.shapes[ball].frame == -1 and c.shape_index("hand") == 2
    assert c.frames_with_shapes() == sorted(arm.frame_index(n)
                                            for n in ("base", "upper", "fore", "hand", "slider"))
    pairs = {(names[p.first], names[p.second]) for p in c.pairs}
    # Adjacent frames (one joint apart) are left out; the obstacle meets every robot shape.
    assert pairs == {("upper", "hand"), ("upper", "finger"), ("fore", "finger"),
                     ("fore", "base"), ("hand", "base"), ("finger", "base"),
                     ("upper", "ball"), ("fore", "ball"), ("hand", "ball"), ("finger", "ball"),
                     ("base", "ball")}
    assert sum(g.end - g.begin for g in c.group_pairs) == len(c.pairs)
    assert sorted(i for g in c.groups for i in g.shapes) == list(range(6))
    assert "6 shapes" in c.summary() and repr(c).startswith("CollisionModel(")
    with pytest.raises(wbik.ModelError, match="hnad"):
        c.shape_index("hnad")

    data = wbik.Data(arm)
    for seed in range(30):
        q = wbik.random_configuration(arm, seed=seed)
        wbik.forward_kinematics(arm, data, q)
        expected = brute_force_distances(c, data)
        best = wc.closest_pair(c, data)
        assert best.pair == int(np.argmin(expected))
        assert best.result.distance == pytest.approx(expected.min(), abs=1e-12)
        assert wc.closest_pair(c, data, broad_phase=False).checked == len(c.pairs)
        cutoff = np.sort(expected)[3] + 1e-9
        found = wc.pairs_closer_than(c, data, cutoff)
        assert sorted(p for p, _ in found) == sorted(np.flatnonzero(expected < cutoff))
        for p, r in found:
            assert r.distance == pytest.approx(expected[p], abs=1e-12)
        visited = []
        checked = wc.for_each_pair_closer_than(c, data, cutoff,
                                               lambda p, r: visited.append((p, r.distance)),
                                               broad_phase=False)
        assert checked == len(c.pairs) and sorted(visited) == sorted(
            (p, r.distance) for p, r in found)
    # visit() may change the model it visits: it is called once the search is over.
    grown = wc.CollisionModel(arm)
    grown.add_shape("hand", "hand", wc.Shape.sphere(0.05))
    grown.add_obstacle("ball", wc.Shape.sphere(0.1), pose())
    added = []
    wc.for_each_pair_closer_than(grown, data, math.inf, lambda p, r: added.append(
        [grown.add_obstacle(f"more{k}", wc.Shape.sphere(0.1), pose()) for k in range(50)]))
    assert len(added) == 1 and len(grown.shapes) == 52 and len(grown.pairs) == 51
    T = c.shape_pose("fore", data)
    np.testing.assert_allclose(T, data.frame_pose[arm.frame_index("fore")] @ pose(None, [0, 0, 0.15]))

    # Moving the obstacle, exclusions.
    assert c.set_obstacle_pose(ball, pose(None, [2.0, 0.0, 0.0]))
    np.testing.assert_allclose(c.shape_pose("ball", data)[:3, 3], [2, 0, 0])
    assert not c.set_obstacle_pose("hand", pose())  # not an obstacle
    with pytest.raises(IndexError):
        c.set_obstacle_pose(17, pose())
    before = len(c.pairs)
    c.exclude_shape_pair("upper", "hand")
    c.exclude_frame_pair("base", "slider")
    assert len(c.pairs) == before - 2
    with pytest.raises(ValueError, match="frames"):
        wc.closest_pair(c, wbik.Data(wbik.load_urdf(ASIMO)))
    with pytest.raises(wbik.ModelError):
        c.add_shape("x", "nowhere", wc.Shape.sphere(0.1))


COLLISION_URDF = """<?xml version="1.0"?>
<robot name="two">
  <link name="a"><collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="b">
    <collision><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
    <collision><geometry><mesh filename="package://two/b.stl"/></geometry></collision>
  </link>
  <link name="c"><collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision></link>
  <link name="d"/>
  <joint name="ab" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="bc" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.3 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="cd" type="fixed"><parent link="c"/><child link="d"/><origin xyz="0.1 0 0"/></joint>
</robot>
"""


def test_loading_collision_geometry_from_urdf_and_srdf():
    model = wbik.load_urdf_string(COLLISION_URDF)
    c = wc.load_urdf_collision_string(model, COLLISION_URDF)
    types = [(g.name, g.frame, g.shape.type) for g in c.shapes]
    assert [t[2] for t in types] == [wc.ShapeType.SPHERE, wc.ShapeType.CYLINDER, wc.ShapeType.BOX]
    assert [c.frame_names()[t[1]] for t in types] == ["a", "b", "c"]
    assert c.frame_names() == model.frame_names()
    sphere, cylinder, box = c.shapes
    assert sphere.shape.radius == 0.05 and cylinder.shape.half_length == pytest.approx(0.1)
    np.testing.assert_allclose(sphere.placement, pose(None, [0, 0, 0.1]))
    np.testing.assert_allclose(cylinder.placement[:3, 2], [1, 0, 0], atol=1e-12)  # Ry(pi/2) z
    np.testing.assert_allclose(box.shape.half_extents, [0.05, 0.1, 0.15])
    assert [s.link for s in c.skipped_geometry] == ["b"] and "mesh" in c.skipped_geometry[0].reason
    assert c.links_without_shapes() == ["d"] or "d" in c.links_without_shapes()
    assert "skipped" in c.summary()
    assert [(p.first, p.second) for p in c.pairs] == [(0, 2)]  # a-b and b-c are adjacent
    wc.apply_srdf_string(c, '<robot name="two"><disable_collisions link1="a" link2="c" '
                            'reason="Never"/></robot>')
    assert c.pairs == [] or len(c.pairs) == 0
    with pytest.raises(wbik.ModelError, match="not valid XML|no <robot>"):
        wc.apply_srdf_string(c, "<robot")
    with pytest.raises(wbik.ModelError, match="aa|near|unknown"):
        wc.apply_srdf_string(c, '<robot name="x"><disable_collisions link1="aa" link2="c"/></robot>')
    with pytest.raises(wbik.ModelError, match="missing.srdf"):
        wc.apply_srdf_file(c, "/nonexistent/missing.srdf")
    with pytest.raises(wbik.ModelError, match="missing.urdf"):
        wc.load_urdf_collision_file(model, "/nonexistent/missing.urdf")


def test_unitree_h1_collision_geometry():
    path = SHARED_URDF_DIR / "unitree_h1.urdf"
    if not path.exists():
        pytest.skip(f"{path} is absent")
    model = wbik.load_urdf(path)
    c = wc.load_urdf_collision_file(model, str(path))
    assert len(c.shapes) == 23 and len(c.pairs) == 219
    data = wbik.Data(model)
    for seed in range(20):
        wbik.forward_kinematics(model, data, wbik.random_configuration(model, seed=seed))
        broad, every = wc.closest_pair(c, data), wc.closest_pair(c, data, broad_phase=False)
        assert broad.pair == every.pair and broad.result.distance == every.result.distance
        assert broad.checked < every.checked == 219


# ---- costs ----

def cost_formula(distances, safety, weight):
    close = distances[distances < safety]
    return weight * np.sum(0.5 * ((safety - close) / safety) ** 2)


def close_configurations(arm, c, safety, count):
    """Random configurations where some checked pair is closer than the safety distance."""
    data = wbik.Data(arm)
    found = []
    seed = 0
    while len(found) < count:
        q = wbik.random_configuration(arm, seed=1000 + seed, margin=0.05)
        seed += 1
        wbik.forward_kinematics(arm, data, q)
        if brute_force_distances(c, data).min() < safety:
            found.append(q)
    return found


def test_collision_cost_value_and_gradient(arm):
    c, ball = arm_collision_model(arm)
    safety, weight = 0.15, 3.0
    cost = wbik.CollisionCost(arm, c, safety, weight)
    assert cost.safety_distance == safety and cost.weight == weight
    assert len(cost.collision_model.shapes) == 6
    assert cost.frames_read() == c.frames_with_shapes()
    assert repr(cost) == "CollisionCost(safety_distance=0.15, weight=3.0, 11 pairs)"
    data = wbik.Data(arm)

    def value(x):
        wbik.forward_kinematics(arm, data, x)
        return cost.value(arm, data, x)

    for q in close_configurations(arm, c, safety, 20):
        wbik.forward_kinematics(arm, data, q)
        expected = cost_formula(brute_force_distances(c, data), safety, weight)
        assert expected > 0.0
        assert cost.value(arm, data, q) == pytest.approx(expected, rel=1e-12)
        g = cost.gradient(arm, data, q)
        numeric = central_difference(lambda x: np.array([value(x)]), q, h=1e-7)[0]
        np.testing.assert_allclose(g, numeric, rtol=1e-5, atol=1e-7 * max(1.0, np.abs(g).max()))

    # The obstacle moves through the cost (its own copy), not through the model it was made from.
    q = close_configurations(arm, c, safety, 1)[0]
    wbik.forward_kinematics(arm, data, q)
    before = cost.value(arm, data, q)
    c.set_obstacle_pose(ball, pose(None, [5, 5, 5]))
    assert cost.value(arm, data, q) == before
    moved = wc.CollisionModel(arm)  # only the ball: its cost at a known distance
    moved.add_shape("hand", "hand", wc.Shape.sphere(0.05), pose(None, [0, 0, 0.05]))
    ball_only = moved.add_obstacle("ball", wc.Shape.sphere(0.1), pose(None, [5, 5, 5]))
    ball_cost = wbik.CollisionCost(arm, moved, safety, weight)
    assert ball_cost.value(arm, data, q) == 0.0
    hand = data.frame_pose[arm.frame_index("hand")] @ [0, 0, 0.05, 1]
    assert ball_cost.set_obstacle_pose("ball", pose(None, hand[:3] + [0.2, 0, 0]))
    assert ball_cost.value(arm, data, q) == pytest.approx(
        0.5 * weight * ((safety - 0.05) / safety) ** 2, rel=1e-12)
    assert not ball_cost.set_obstacle_pose("hand", pose())
    assert ball_only == 1

    # The cost alone as the solver's cost: with no task the step is the null-space descent, which
    # must lower H.
    alone = wbik.CollisionCost(arm, c, safety, weight)  # c's ball has moved away: self-collision
    solver = wbik.Solver(arm, wbik.TaskSet(), alone)
    x = close_configurations(arm, c, safety, 2)[1]
    wbik.forward_kinematics(arm, data, x)
    values = [alone.value(arm, data, x)]
    for _ in range(50):
        assert solver.step(data, x, 0.01)
        wbik.forward_kinematics(arm, data, x)
        values.append(alone.value(arm, data, x))
    assert np.all(np.diff(values) < 0.0) and values[-1] < values[0] - 0.1

    for bad in ((0.0, 1.0), (math.inf, 1.0), (0.1, -1.0)):
        with pytest.raises(ValueError):
            wbik.CollisionCost(arm, c, *bad)
    asimo = wbik.load_urdf(ASIMO)
    with pytest.raises(ValueError, match="another model"):
        wbik.CollisionCost(asimo, c, 0.1)
    with pytest.raises(ValueError, match="another model"):
        cost.value(asimo, wbik.Data(asimo), np.zeros(asimo.nq))
    with pytest.raises(ValueError, match="another model"):  # through the base class too
        wbik.Cost.gradient(cost, asimo, wbik.Data(asimo), np.zeros(asimo.nq))
    with pytest.raises(ValueError, match="another model"):
        wbik.JointLimitCost(arm).value(asimo, wbik.Data(asimo), np.zeros(asimo.nq))
    with pytest.raises(ValueError, match="entries"):
        cost.gradient(arm, data, np.zeros(2))


def test_weighted_cost_sum(arm):
    c, _ = arm_collision_model(arm)
    limits = wbik.JointLimitCost(arm)
    collision = wbik.CollisionCost(arm, c, 0.15)
    total = wbik.WeightedCostSum(arm)
    assert total.add(limits, 2.0).add(collision, 10.0) is total and len(total) == 2
    assert repr(total) == "WeightedCostSum(2 terms)" and total.size == 2
    assert set(total.frames_read()) == set(collision.frames_read())
    data = wbik.Data(arm)
    for q in close_configurations(arm, c, 0.15, 5):
        wbik.forward_kinematics(arm, data, q)
        assert total.value(arm, data, q) == pytest.approx(
            2.0 * limits.value(q) + 10.0 * collision.value(arm, data, q), rel=1e-12)
        np.testing.assert_allclose(total.gradient(arm, data, q),
                                   2.0 * limits.gradient(q) + 10.0 * collision.gradient(arm, data, q),
                                   rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="itself"):
        total.add(total)
    outer = wbik.WeightedCostSum(arm)
    outer.add(total)
    with pytest.raises(ValueError, match="itself"):
        total.add(outer)
    with pytest.raises(ValueError, match="weights"):
        outer.add(limits, -1.0)
    asimo = wbik.load_urdf(ASIMO)
    with pytest.raises(wbik.ModelError, match="another model"):
        outer.add(wbik.JointLimitCost(asimo))

    # The sum keeps its terms alive, the solver its cost.
    q = close_configurations(arm, c, 0.15, 1)[0]
    wbik.forward_kinematics(arm, data, q)
    expected = total.value(arm, data, q)
    del limits, collision
    gc.collect()
    assert total.value(arm, data, q) == expected
    tasks = wbik.TaskSet()
    tasks.add_position_task(arm, "slider").set_reference([0.1, 0.1, 0.6])
    solver = wbik.Solver(arm, tasks, total)
    # Its kinematic subset was sized from the terms' frames: no terms may come later.
    with pytest.raises(ValueError, match="already a solver's cost"):
        total.add(wbik.JointLimitCost(arm))
    outer.add(wbik.JointLimitCost(arm))  # not a solver's cost itself
    inner = wbik.WeightedCostSum(arm)
    wbik.Solver(arm, tasks, wbik.WeightedCostSum(arm).add(inner))
    with pytest.raises(ValueError, match="already a solver's cost"):
        inner.add(wbik.JointLimitCost(arm))
    del total, outer
    gc.collect()
    x = q.copy()
    assert solver.step(wbik.Data(arm), x, 0.01)


# ---- closed loop: a planar chain keeps its links clear of an approaching ball ----

CHAIN_URDF = """<?xml version="1.0"?>
<robot name="chain">
  <link name="base"/>{links}
</robot>
"""


def chain_model(n=5, length=0.25):
    parts = []
    parent = "base"
    for i in range(n):
        origin = "0 0 0" if i == 0 else f"{length} 0 0"
        parts.append(f'<link name="l{i}"/><joint name="j{i}" type="revolute"><parent link="{parent}"/>'
                     f'<child link="l{i}"/><origin xyz="{origin}"/><axis xyz="0 0 1"/>'
                     f'<limit lower="-2.6" upper="2.6" effort="1" velocity="2"/></joint>')
        parent = f"l{i}"
    parts.append(f'<link name="tip"/><joint name="tip_joint" type="fixed"><parent link="{parent}"/>'
                 f'<child link="tip"/><origin xyz="{length} 0 0"/></joint>')
    model = wbik.load_urdf_string(CHAIN_URDF.format(links="".join(parts)))
    c = wc.CollisionModel(model)
    along_x = pose(wbik.axis_rotation([0.0, 1.0, 0.0], math.pi / 2), [length / 2, 0, 0])
    for i in range(n):
        c.add_shape(f"link{i}", f"l{i}", wc.Shape.capsule(0.03, length), along_x)
    ball = c.add_obstacle("ball", wc.Shape.sphere(0.08), pose(None, [0.6, 0.6, 0.0]))
    return model, c, ball


def chain_scene():
    """The stretched-out chain with its tip held in place, and the path of a ball from beside the
    chain onto the middle of it."""
    model, c, ball = chain_model()
    tasks = wbik.TaskSet()
    tip = tasks.add_position_task(model, "tip", axes="xy")
    q = np.array([0.5, -0.25, -0.25, -0.25, -0.25])
    data = wbik.Data(model)
    wbik.forward_kinematics(model, data, q)
    tip.set_reference(data.frame_pose[model.frame_index("tip")][:2, 3])
    mid = 0.5 * (data.frame_pose[model.frame_index("l2")][:3, 3] +
                 data.frame_pose[model.frame_index("l3")][:3, 3])
    normal = np.array([-mid[1], mid[0], 0.0]) / np.linalg.norm(mid[:2])
    return model, c, ball, tasks, tip, q, data, mid + 0.5 * normal, mid - 0.05 * normal


def run_chain(with_cost, steps=600):
    """The tip holds its place while the ball moves onto the middle of the stretched-out chain;
    returns the least distance between the ball and a link over the run."""
    model, c, ball, tasks, tip, q, data, start, end = chain_scene()
    collision = wbik.CollisionCost(model, c, 0.1, 1.0)
    cost = wbik.WeightedCostSum(model).add(wbik.JointLimitCost(model), 1.0)
    if with_cost:
        cost.add(collision, 50.0)
    solver = wbik.Solver(model, tasks, cost)
    least = math.inf
    for k in range(steps):
        at = start + min(1.0, k / (0.8 * steps)) * (end - start)
        collision.set_obstacle_pose(ball, pose(None, at))
        c.set_obstacle_pose(ball, pose(None, at))
        assert solver.step(data, q, 0.01)
        wbik.forward_kinematics(model, data, q)
        ball_pairs = [r.distance for p, r in wc.pairs_closer_than(c, data, math.inf)
                      if c.pairs[p].second == ball]
        least = min(least, min(ball_pairs))
    tip_error = np.linalg.norm(data.frame_pose[model.frame_index("tip")][:2, 3] - tip.reference)
    return least, tip_error


def test_collision_cost_keeps_the_chain_clear_in_a_solve():
    without, _ = run_chain(False)
    with_cost, tip_error = run_chain(True)
    # The ball's path crosses a link's axis: minus the sum of the radii, 0.11 m, without the cost.
    assert without < -0.1
    # With it the least distance stays near the safety distance, 0.1 m, and well above zero.
    assert with_cost > 0.08
    assert tip_error < 1e-4  # the task still holds: the clearance came from the null space


def test_distance_constraints_keep_the_chain_clear_and_report():
    """The ball of run_chain moves onto the chain with the joint-limit cost alone: the hard
    distance constraints keep every link at d_s from it, the step reports what it held."""
    model, c, ball, tasks, tip, q, data, start, end = chain_scene()
    options = wbik.CollisionConstraintOptions()
    options.safety_distance = 0.02
    options.influence_distance = 0.08
    options.approach_speed = 0.3
    constraint = wbik.CollisionConstraint(model, c, options)
    assert "max_pairs=8" in repr(constraint)
    # The bound is the damper's formula, capped at one step.
    rate = 0.3 / 0.06
    assert wbik.CollisionConstraint.velocity_bound(0.05, 0.01, options) == pytest.approx(
        -rate * 0.03, abs=1e-15)
    assert wbik.CollisionConstraint.velocity_bound(0.05, 1.0, options) == pytest.approx(
        -0.03, abs=1e-15)
    solver = wbik.Solver(model, tasks, wbik.JointLimitCost(model))
    solver.set_collision_constraint(constraint)
    least, held = math.inf, 0
    for k in range(600):
        at = start + min(1.0, k / 480) * (end - start)
        constraint.set_obstacle_pose("ball", pose(None, at))
        # The ball closes in by itself: the rows must make up for its velocity too.
        moving = (end - start) / 4.8 if k < 480 else np.zeros(3)
        assert constraint.set_obstacle_velocity("ball", moving)
        c.set_obstacle_pose(ball, pose(None, at))
        status = solver.step(data, q, 0.01)
        assert status
        held += status.distances.active
        if status.distances.pairs:
            assert status.distances.closest_pair >= 0
            assert status.distances.closest_distance < options.influence_distance
        # Every row holds for the velocity the step returned.
        for r in range(constraint.rows):
            assert constraint.gradient(r) @ solver.joint_velocity >= \
                constraint.bound(r) - 1e-6 * (1 + abs(constraint.bound(r)))
        wbik.forward_kinematics(model, data, q)
        least = min(least, min(r.distance for p, r in wc.pairs_closer_than(c, data, math.inf)
                               if c.pairs[p].second == ball))
    assert held > 10
    assert least > 0.9 * options.safety_distance  # -0.11 m without (the cost test above)
    # The row of the closest pair is its distance's derivative (central differences).
    wbik.forward_kinematics(model, data, q)
    assert constraint.update(model, data, 0.01) > 0
    k = constraint.closest_row
    pair = constraint.pair(k)

    def pair_distance(x):
        d = wbik.Data(model)
        wbik.forward_kinematics(model, d, x)
        return [r.distance for p, r in wc.pairs_closer_than(c, d, math.inf) if p == pair][0]

    numeric = central_difference(lambda x: [pair_distance(x)], q)[0]
    np.testing.assert_allclose(constraint.gradient(k), numeric, atol=1e-6)
    with pytest.raises(IndexError):
        constraint.gradient(constraint.rows)
    with pytest.raises(ValueError):
        bad = wbik.CollisionConstraintOptions()
        bad.influence_distance = 0.0
        wbik.CollisionConstraint(model, c, bad)
    solver.set_collision_constraint(None)
    assert solver.step(data, q, 0.01).distances.pairs == 0


def test_the_collision_example_of_the_docs_runs(tmp_path, capsys):
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    section = text[text.index("## Collision avoidance"):]
    code = section[section.index("```python") + len("```python"):]
    code = code[:code.index("```")]
    srdf = tmp_path / "asimo.srdf"
    srdf.write_text('<robot name="asimo"><disable_collisions link1="l_hand" link2="r_hand"/>'
                    '</robot>')
    table_poses = [pose(None, [0.6, 0.0, 0.7 - 0.001 * k]) for k in range(50)]
    names = {"urdf_path": str(ASIMO), "srdf_path": str(srdf), "hand_target": [0.3, 0.2, 0.75],
             "table_poses": table_poses}
    exec(compile(code, "docs/python.md", "exec"), names)
    out = capsys.readouterr().out
    assert "forearm table" in out or "table forearm" in out  # the only pair: forearm, table
    np.testing.assert_allclose(names["collision"].collision_model.shapes[names["table"]].placement,
                               table_poses[-1])
    assert np.abs(names["q"]).max() > 0.0  # it stepped


def test_the_collision_case_of_the_binding_benchmark():
    spec = importlib.util.spec_from_file_location(
        "python_bindings", SOURCE_DIR / "bench" / "python_bindings.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    solver, data, q, cost = bench.collision_set_up()
    wbik.forward_kinematics(solver.model, data, q)
    assert cost.value(solver.model, data, q) > 0.0  # a pair is inside the safety distance
    python_step, cpp_step = bench.collision_overhead(200, 1)
    assert python_step > 0.0 and cpp_step > 0.0


def rpy_matrix(roll, pitch, yaw):
    def rot(axis, angle):
        return wbik.axis_rotation(np.eye(3)[axis], angle)
    return rot(2, yaw) @ rot(1, pitch) @ rot(0, roll)


@pytest.mark.parametrize("name", ["unitree_h1.urdf", "panda.urdf"])
def test_collision_geometry_of_real_robots_against_their_urdf(name):
    """Every <collision> of the file, read here with ElementTree, is a shape on its link with
    the file's sizes and origin, or (a mesh) an entry of skipped_geometry."""
    import xml.etree.ElementTree as ET
    path = SHARED_URDF_DIR / name
    if not path.exists():
        pytest.skip(f"{path} is absent")
    model = wbik.load_urdf(path)
    c = wc.load_urdf_collision_file(model, str(path))
    expected_shapes, expected_skipped = [], []
    for link in ET.parse(path).getroot().iter("link"):
        for element in link.findall("collision"):
            geometry = list(element.find("geometry"))[0]
            if geometry.tag == "mesh":
                expected_skipped.append(link.get("name"))
                continue
            origin = element.find("origin")
            xyz = [float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None
                                      else "0 0 0").split()]
            rpy = [float(v) for v in (origin.get("rpy", "0 0 0") if origin is not None
                                      else "0 0 0").split()]
            expected_shapes.append((link.get("name"), geometry, pose(rpy_matrix(*rpy), xyz)))
    assert [s.link for s in c.skipped_geometry] == expected_skipped
    assert len(c.shapes) == len(expected_shapes)
    for g, (link, geometry, placement) in zip(c.shapes, expected_shapes):
        assert c.frame_names()[g.frame] == link
        np.testing.assert_allclose(g.placement, placement, atol=1e-12)
        if geometry.tag == "sphere":
            assert g.shape.type == wc.ShapeType.SPHERE
            assert g.shape.radius == pytest.approx(float(geometry.get("radius")))
        elif geometry.tag == "cylinder":
            assert g.shape.type == wc.ShapeType.CYLINDER
            assert g.shape.radius == pytest.approx(float(geometry.get("radius")))
            assert 2 * g.shape.half_length == pytest.approx(float(geometry.get("length")))
        else:
            assert geometry.tag == "box" and g.shape.type == wc.ShapeType.BOX
            np.testing.assert_allclose(2 * g.shape.half_extents,
                                       [float(v) for v in geometry.get("size").split()])
    links_with_shapes = {c.frame_names()[g.frame] for g in c.shapes}
    assert set(c.links_without_shapes()).isdisjoint(links_with_shapes)
    for link in set(expected_skipped) - links_with_shapes:
        assert link in c.links_without_shapes() and link in c.summary()
