"""A tf2-style transform buffer over a bag's /tf and /tf_static, for the bag checks: it
looks a frame up in another at a time the way tf2's BufferCore does, interpolating each
moving transform between its two samples around that time (linear in translation,
slerp in rotation) and refusing, as tf2 does, a time outside a moving transform's
samples: an extrapolation.

Poses are (translation (x, y, z), quaternion (x, y, z, w)) tuples; `parent_from_child`
maps a point in the child frame into the parent frame.
"""

import bisect
import math


class ExtrapolationError(Exception):
    pass


class TfLookupError(Exception):
    pass


def quat_multiply(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def quat_rotate(q, v):
    x, y, z, w = quat_multiply(quat_multiply(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)


def compose(a, b):
    """a * b: the pose b expressed in a's parent."""
    ta, qa = a
    tb, qb = b
    rotated = quat_rotate(qa, tb)
    return (tuple(ta[i] + rotated[i] for i in range(3)), quat_multiply(qa, qb))


def inverse(a):
    t, q = a
    q_inv = (-q[0], -q[1], -q[2], q[3])
    back = quat_rotate(q_inv, t)
    return ((-back[0], -back[1], -back[2]), q_inv)


def slerp(a, b, t):
    dot = sum(x * y for x, y in zip(a, b))
    if dot < 0.0:
        b, dot = tuple(-x for x in b), -dot
    if dot > 0.9995:
        mixed = tuple(x + (y - x) * t for x, y in zip(a, b))
    else:
        theta = math.acos(min(1.0, dot))
        wa = math.sin((1.0 - t) * theta) / math.sin(theta)
        wb = math.sin(t * theta) / math.sin(theta)
        mixed = tuple(wa * x + wb * y for x, y in zip(a, b))
    norm = math.sqrt(sum(x * x for x in mixed))
    return tuple(x / norm for x in mixed)


def pose_of(transform):
    """A geometry_msgs/Transform as a pose tuple."""
    t, r = transform.translation, transform.rotation
    return ((t.x, t.y, t.z), (r.x, r.y, r.z, r.w))


class TfBuffer:
    def __init__(self):
        self.static = {}  # child -> (parent, pose)
        self.moving = {}  # child -> (parent, [stamps], [poses]), stamps sorted

    def add(self, parent, child, stamp_ns, pose, static=False):
        if static:
            self.static[child] = (parent, pose)
            return
        known_parent, stamps, poses = self.moving.setdefault(child, (parent, [], []))
        if known_parent != parent:
            raise TfLookupError(f"{child} has two parents: {known_parent} and {parent}")
        index = bisect.bisect_left(stamps, stamp_ns)
        if index < len(stamps) and stamps[index] == stamp_ns:
            poses[index] = pose
        else:
            stamps.insert(index, stamp_ns)
            poses.insert(index, pose)

    def parent_of(self, child):
        if child in self.static:
            return self.static[child][0]
        if child in self.moving:
            return self.moving[child][0]
        return None

    def _link(self, child, stamp_ns):
        """parent_from_child at stamp_ns for one edge of the tree."""
        if child in self.static:
            return self.static[child][1]
        parent, stamps, poses = self.moving[child]
        if not stamps or stamp_ns < stamps[0] or stamp_ns > stamps[-1]:
            span = f"{stamps[0]}..{stamps[-1]} ns" if stamps else "no samples"
            raise ExtrapolationError(f"{parent} -> {child} at {stamp_ns} ns: outside its samples ({span})")
        index = bisect.bisect_left(stamps, stamp_ns)
        if stamps[index] == stamp_ns:
            return poses[index]
        t0, t1 = stamps[index - 1], stamps[index]
        (p0, q0), (p1, q1) = poses[index - 1], poses[index]
        f = (stamp_ns - t0) / (t1 - t0)
        return (tuple(a + (b - a) * f for a, b in zip(p0, p1)), slerp(q0, q1, f))

    def _root_from(self, frame, stamp_ns):
        """(root, root_from_frame) at stamp_ns."""
        pose = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
        hops = 0
        while self.parent_of(frame) is not None:
            pose = compose(self._link(frame, stamp_ns), pose)
            frame = self.parent_of(frame)
            hops += 1
            if hops > 100:
                raise TfLookupError(f"a loop above {frame}")
        return frame, pose

    def lookup(self, target, source, stamp_ns):
        """target_from_source at stamp_ns, as tf2's lookupTransform(target, source, time)."""
        root_a, root_from_source = self._root_from(source, stamp_ns)
        root_b, root_from_target = self._root_from(target, stamp_ns)
        if root_a != root_b:
            raise TfLookupError(f"{source} and {target} are not in one tree ({root_a}, {root_b})")
        return compose(inverse(root_from_target), root_from_source)
