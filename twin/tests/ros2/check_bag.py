"""Reads a run's ROS 2 bag (`twin run --mcap`) back with the ROS 2 tools' own readers
(`mcap` and `mcap-ros2-support`) and checks it against the run's folder: the topics and
their counts, the stamps on the sim clock, the LaserScan's geometry and its ranges against
scans.jsonl, the TF tree against the URDF, and each mapping method's poses against its TUM
trajectory; and every message against rosbags' own copy of the ROS 2 (Humble) message
types: it must decode and encode back to the same bytes.

Usage: check_bag.py BAG RUN_DIR [--hardware | --replay]

Prints one line per check passed; exits 1 with the failed check's measured values.
"""

import json
import math
import struct
import sys
import xml.etree.ElementTree as ElementTree
from collections import defaultdict
from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from tf_buffer import ExtrapolationError, TfBuffer, TfLookupError, compose, pose_of

URG_FRONT_STEP = 384
URG_STEPS_PER_TURN = 1024
URG_SCAN_PERIOD_S = 0.1
METHODS = ("odometry", "icp_nearest", "icp_interpolated")


class CheckFailed(Exception):
    pass


def check(condition, what, measured=""):
    if not condition:
        raise CheckFailed(f"{what}: {measured}")


def f32(value):
    return struct.unpack("<f", struct.pack("<f", value))[0]


def stamp_ns(header_stamp):
    return header_stamp.sec * 1_000_000_000 + header_stamp.nanosec


def stored(pose):
    """A scans.jsonl pose as a pose tuple."""
    return (tuple(pose["xyz_m"]), tuple(pose["quat_xyzw"]))


def pose_distance(a, b):
    """Translation difference, m, and rotation difference, rad, of two poses."""
    dt = math.dist(a[0], b[0])
    dot = abs(sum(x * y for x, y in zip(a[1], b[1])))
    return dt, 2.0 * math.acos(min(1.0, dot))


def largest_gap_ns(stamps):
    return max((b - a for a, b in zip(stamps, stamps[1:])), default=0)


def check_time(by_topic, lines, run_dir, mapping, with_truth, hardware):
    """One time per scan, and tf2 lookups at it: every scan's laser is looked up in odom,
    map and world at the scan's stamp, interpolated and never extrapolated, and equals
    eq. (1)'s pose in scans.jsonl; the estimate is on /tf at a steady rate from the start;
    the TUM files are stamped as the scans; the IMU spans the run."""
    buffer = TfBuffer()
    for topic in ("/tf_static", "/tf"):
        for _, message, _ in by_topic[topic]:
            for transform in message.transforms:
                buffer.add(
                    transform.header.frame_id,
                    transform.child_frame_id,
                    stamp_ns(transform.header.stamp),
                    pose_of(transform.transform),
                    static=topic == "/tf_static",
                )
    scan_stamps = [line["first_beam_ns"] for line in lines]
    check([t for t, _, _ in by_topic["/scan"]] == scan_stamps, "/scan at each line's first_beam_ns", scan_stamps[:3])
    check([t for t, _, _ in by_topic["/odom"]] == scan_stamps, "/odom at each scan's stamp", scan_stamps[:3])
    worst_m, worst_rad = 0.0, 0.0
    for line, stamp in zip(lines, scan_stamps):
        try:
            odom_from_laser = buffer.lookup("odom", "laser", stamp)
            buffer.lookup("map", "laser", stamp)
            buffer.lookup("world", "laser", stamp)
            if with_truth and not hardware:
                buffer.lookup("world", "laser_truth", stamp)
        except (ExtrapolationError, TfLookupError) as err:
            check(False, f"scan {line['index']}: a tf2 lookup at its stamp", err)
        expected = compose(stored(line["map_from_base"]), stored(line["base_from_laser"]))
        dt, dr = pose_distance(odom_from_laser, expected)
        worst_m, worst_rad = max(worst_m, dt), max(worst_rad, dr)
    check(worst_m < 1e-5 and worst_rad < 1e-5, "tf's laser at each scan's stamp is scans.jsonl's", f"{worst_m} m, {worst_rad} rad")
    print(f"tf2 lookups: laser in odom, map and world at all {len(lines)} scan stamps, none extrapolated; laser in odom equals scans.jsonl's within {worst_m:.1e} m, {worst_rad:.1e} rad")

    base = sorted(
        stamp_ns(t.header.stamp)
        for _, message, _ in by_topic["/tf"]
        for t in message.transforms
        if t.child_frame_id == "base_link"
    )
    gap = largest_gap_ns([t for t in base if t <= scan_stamps[-1]])
    check(base[0] == 0, "odom -> base_link from the run's start", base[0])
    check(gap <= 40_000_000, "odom -> base_link at least every 40 ms up to the last scan", f"{gap} ns")
    print(f"odom -> base_link: {len(base)} samples from 0 s, largest gap {gap / 1e6:.1f} ms")

    if mapping:
        names = list(METHODS) + (["ground_truth"] if with_truth else [])
        for name in names:
            rows = [
                float(row.split()[0])
                for row in (run_dir / f"trajectory_{name}.tum").read_text().splitlines()
                if row and not row.startswith("#")
            ]
            off = max(abs(t * 1e9 - s) for t, s in zip(rows, scan_stamps))
            check(len(rows) == len(scan_stamps) and off <= 1000, f"trajectory_{name}.tum at the scans' stamps", f"{off} ns")
        print(f"TUM files ({', '.join(names)}): stamped at the scans' first beams")

    imu = [t for t, _, _ in by_topic["/imu/data_raw"]]
    if not hardware:
        gap = largest_gap_ns(imu)
        check(imu[0] <= scan_stamps[0] and imu[-1] >= scan_stamps[-1], "the IMU spans every scan", (imu[0], imu[-1]))
        check(gap <= 250_000_000, "the IMU at least every 250 ms", f"{gap} ns")
        print(f"IMU: {len(imu)} samples over {imu[0] / 1e9:.3f}..{imu[-1] / 1e9:.3f} s, largest gap {gap / 1e6:.1f} ms")


def read_bag(path):
    """Every message as (topic, channel, schema, log_time, decoded), in log-time order."""
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        messages = [
            (channel.topic, channel, schema, message.log_time, decoded)
            for schema, channel, message, decoded in reader.iter_decoded_messages(
                log_time_order=True
            )
        ]
    return header, summary, messages


def check_wire_format(path):
    """Every message decodes with rosbags' ROS 2 Humble types and encodes back the same."""
    store = get_typestore(Stores.ROS2_HUMBLE)
    count = 0
    with open(path, "rb") as stream:
        for schema, channel, message in make_reader(stream).iter_messages():
            decoded = store.deserialize_cdr(message.data, schema.name)
            again = bytes(store.serialize_cdr(decoded, schema.name))
            check(again == message.data, f"{channel.topic}: rosbags re-encodes the same bytes", f"{len(again)} vs {len(message.data)} bytes")
            count += 1
    return count


def check_rosbags_reader(path, counts):
    """rosbags' own bag reader (evo's) opens the file and counts the same messages."""
    seen = defaultdict(int)
    with AnyReader([path]) as reader:
        for connection, _, raw in reader.messages():
            reader.deserialize(raw, connection.msgtype)
            seen[connection.topic] += 1
    check(dict(seen) == counts, "rosbags' reader sees the same messages", dict(seen))


def main():
    bag_path, run_dir = Path(sys.argv[1]), Path(sys.argv[2])
    # A replay's bag (`twin replay --mcap`) holds what the scan log does: no true poses as
    # they came (as through the drivers) and no accelerometer samples.
    replay = "--replay" in sys.argv[3:]
    hardware = "--hardware" in sys.argv[3:] or replay
    report = json.loads((run_dir / "report.json").read_text())
    lines = [json.loads(line) for line in (run_dir / "scans.jsonl").read_text().splitlines()]
    mapping = "mapping" in report
    sim_end_ns = round(report["sim_time_s"] * 1e9)

    header, summary, messages = read_bag(bag_path)
    check(header.profile == "ros2", "the profile is ros2", header.profile)
    for channel in summary.channels.values():
        schema = summary.schemas[channel.schema_id]
        check(channel.message_encoding == "cdr", f"{channel.topic} is CDR", channel.message_encoding)
        check(schema.encoding == "ros2msg", f"{channel.topic}'s schema is ros2msg", schema.encoding)
        qos = channel.metadata.get("offered_qos_profiles", "")
        check("reliability:" in qos and "durability:" in qos, f"{channel.topic} has its QoS", qos)
    print(f"profile ros2, {len(summary.channels)} channels, all CDR with ros2msg schemas and QoS")

    by_topic = defaultdict(list)
    for topic, channel, schema, log_time, decoded in messages:
        by_topic[topic].append((log_time, decoded, schema.name))

    expected_types = {
        "/scan": "sensor_msgs/msg/LaserScan",
        "/scan_cloud": "sensor_msgs/msg/PointCloud2",
        "/tf": "tf2_msgs/msg/TFMessage",
        "/tf_static": "tf2_msgs/msg/TFMessage",
        "/joint_states": "sensor_msgs/msg/JointState",
        "/imu/data_raw": "sensor_msgs/msg/Imu",
        "/odom": "nav_msgs/msg/Odometry",
        "/robot_description": "std_msgs/msg/String",
        "/clock": "rosgraph_msgs/msg/Clock",
    }
    if replay:
        del expected_types["/imu/data_raw"]
    with_truth = all(line.get("truth") for line in lines)
    if with_truth:
        expected_types["/ground_truth/odometry"] = "nav_msgs/msg/Odometry"
    if mapping:
        for method in METHODS:
            expected_types[f"/mapping/{method}/odometry"] = "nav_msgs/msg/Odometry"
            expected_types[f"/mapping/{method}/cloud"] = "sensor_msgs/msg/PointCloud2"
    for topic, type_name in expected_types.items():
        check(topic in by_topic, f"topic {topic} is there", sorted(by_topic))
        names = {name for _, _, name in by_topic[topic]}
        check(names == {type_name}, f"{topic} is {type_name}", names)
    counts = {topic: len(by_topic[topic]) for topic in sorted(by_topic)}
    print(f"topics and counts: {counts}")

    scans = len(lines)
    check(counts["/scan"] == scans, "one LaserScan per scans.jsonl line", f"{counts['/scan']} vs {scans}")
    check(counts["/scan_cloud"] == scans, "one PointCloud2 per scan", counts["/scan_cloud"])
    check(counts["/odom"] == scans, "one /odom per scan", counts["/odom"])
    check(counts["/robot_description"] == 1, "one /robot_description", counts["/robot_description"])
    check(counts["/tf_static"] == 1, "one /tf_static", counts["/tf_static"])
    check((replay or counts["/imu/data_raw"] > 0) and counts["/joint_states"] >= scans, "IMU and joints", counts)
    odom_stamps = [log_time for log_time, _, _ in by_topic["/odom"]]
    if with_truth:
        truth_stamps = [log_time for log_time, _, _ in by_topic["/ground_truth/odometry"]]
        check(truth_stamps == odom_stamps, "the truth at each estimate's stamp", (truth_stamps[:3], odom_stamps[:3]))
    if mapping:
        for method in METHODS:
            stamps = [log_time for log_time, _, _ in by_topic[f"/mapping/{method}/odometry"]]
            check(stamps == odom_stamps, f"{method}: one pose per scan, at the estimate's stamp", len(stamps))

    # Stamps: on the sim clock, log time = header stamp, /clock increasing.
    for topic, entries in by_topic.items():
        for log_time, decoded, _ in entries:
            check(0 <= log_time <= sim_end_ns + 200_000_000, f"{topic} within the run", f"{log_time} ns vs end {sim_end_ns}")
            message_header = getattr(decoded, "header", None)
            if message_header is not None:
                check(stamp_ns(message_header.stamp) == log_time, f"{topic}: header stamp = log time", log_time)
    clock = [stamp_ns(decoded.clock) for _, decoded, _ in by_topic["/clock"]]
    check(all(b > a for a, b in zip(clock, clock[1:])), "/clock increases", clock[:5])
    check(clock[-1] >= sim_end_ns - 100_000_000, "/clock reaches the run's end", f"{clock[-1]} vs {sim_end_ns}")
    print(f"stamps on the sim clock: /clock {clock[0]}..{clock[-1]} ns, end {sim_end_ns} ns")

    # LaserScan: the device's geometry, stamped at the first beam, ranges = scans.jsonl.
    worst = 0.0
    for (log_time, scan, _), line in zip(by_topic["/scan"], lines):
        first, last = line["first_step"], line["last_step"]
        step_rad = 2 * math.pi / URG_STEPS_PER_TURN
        check(scan.header.frame_id == "laser", "LaserScan frame", scan.header.frame_id)
        check(abs(scan.angle_min - f32((first - URG_FRONT_STEP) * step_rad)) < 1e-6, "angle_min", scan.angle_min)
        check(abs(scan.angle_max - f32((last - URG_FRONT_STEP) * step_rad)) < 1e-6, "angle_max", scan.angle_max)
        check(abs(scan.angle_increment - f32(step_rad)) < 1e-9, "angle_increment", scan.angle_increment)
        check(abs(scan.time_increment - f32(URG_SCAN_PERIOD_S / URG_STEPS_PER_TURN)) < 1e-12, "time_increment", scan.time_increment)
        check(abs(scan.scan_time - f32(URG_SCAN_PERIOD_S)) < 1e-9, "scan_time", scan.scan_time)
        check((f32(scan.range_min), f32(scan.range_max)) == (f32(0.02), f32(5.6)), "range limits", (scan.range_min, scan.range_max))
        check(log_time == line["first_beam_ns"], "stamped at the first beam", f"{log_time} vs {line['first_beam_ns']}")
        check(len(scan.ranges) == len(line["ranges_mm"]), "one range per reading", len(scan.ranges))
        for raw_mm, range_m in zip(line["ranges_mm"], scan.ranges):
            if raw_mm >= 20:
                check(range_m == f32(raw_mm / 1000.0), "a distance is its reading", f"{range_m} vs {raw_mm} mm")
                worst = max(worst, abs(range_m * 1000.0 - raw_mm))
            elif raw_mm == 0:
                check(range_m == math.inf, "code 0 is +inf (no return)", range_m)
            else:
                check(math.isnan(range_m), f"code {raw_mm} is NaN", range_m)
    codes = sum(1 for line in lines for raw in line["ranges_mm"] if raw < 20)
    print(f"LaserScan ranges equal scans.jsonl: {scans} scans, largest difference {worst:.2e} mm, {codes} error codes as inf/NaN")

    # PointCloud2 per scan: one float32 xyz point per valid reading, in the map frame.
    for (_, cloud, _), line in zip(by_topic["/scan_cloud"], lines):
        valid = sum(1 for raw in line["ranges_mm"] if raw >= 20)
        check(cloud.header.frame_id == "map", "cloud frame", cloud.header.frame_id)
        check(cloud.width * cloud.height == valid, "one point per valid reading", f"{cloud.width} vs {valid}")
        check(cloud.point_step == 12 and len(cloud.data) == 12 * cloud.width, "xyz float32", cloud.point_step)
        check([f.name for f in cloud.fields] == ["x", "y", "z"], "fields", cloud.fields)
    print("PointCloud2: one point per valid reading, float32 xyz, map frame")

    # TF: a tree holding every URDF link, world -> map -> odom -> base_link, the truth.
    urdf = ElementTree.fromstring(by_topic["/robot_description"][0][1].data)
    links = {link.get("name") for link in urdf.findall("link")}
    parent_of = {}
    for topic in ("/tf_static", "/tf"):
        for _, message, _ in by_topic[topic]:
            for transform in message.transforms:
                child, parent = transform.child_frame_id, transform.header.frame_id
                check(parent_of.get(child, parent) == parent, f"{child} has one parent", (parent_of.get(child), parent))
                parent_of[child] = parent
    chain = ["base_link", "odom", "map", "world"]
    for child, parent in zip(chain, chain[1:]):
        check(parent_of.get(child) == parent, f"{parent} -> {child}", parent_of.get(child))
    for link in links - {"base_link"}:
        frame, hops = link, 0
        while frame != "base_link":
            check(frame in parent_of and hops < 50, f"URDF link {link} reaches base_link in TF", frame)
            frame, hops = parent_of[frame], hops + 1
    if with_truth and not hardware:
        check(parent_of.get("base_link_truth") == "world", "world -> base_link_truth", parent_of.get("base_link_truth"))
    print(f"TF: {len(parent_of)} frames in one tree, all {len(links)} URDF links below base_link")

    check_time(by_topic, lines, run_dir, mapping, with_truth, hardware)

    joints = by_topic["/joint_states"][0][1]
    check(list(joints.name) == ["shoulder_pitch", "elbow_pitch", "wrist_pitch"], "joint names", joints.name)
    if replay:
        print("JointState names ok; no Imu (a scan log holds no accelerometer samples)")
    else:
        gravity = [
            math.sqrt(m.linear_acceleration.x**2 + m.linear_acceleration.y**2 + m.linear_acceleration.z**2)
            for _, m, _ in by_topic["/imu/data_raw"]
        ]
        check(all(8.8 < g < 10.8 for g in gravity), "the accelerometer feels gravity", (min(gravity), max(gravity)))
        check(by_topic["/imu/data_raw"][0][1].orientation_covariance[0] == -1.0, "no orientation", "")
        print(f"JointState names ok; Imu |a| {min(gravity):.3f}..{max(gravity):.3f} m/s^2")

    # Each mapping method's poses are its TUM trajectory's.
    if mapping:
        for method in METHODS:
            tum = [
                [float(v) for v in row.split()]
                for row in (run_dir / f"trajectory_{method}.tum").read_text().splitlines()
                if row and not row.startswith("#")
            ]
            poses = [m for _, m, _ in by_topic[f"/mapping/{method}/odometry"]]
            check(len(tum) == len(poses), f"{method}: as many poses as the TUM file", (len(tum), len(poses)))
            largest = 0.0
            for row, odometry in zip(tum, poses):
                p = odometry.pose.pose.position
                largest = max(largest, abs(p.x - row[1]), abs(p.y - row[2]), abs(p.z - row[3]))
            check(largest < 2e-6, f"{method}: poses equal the TUM file's", f"{largest} m")
            print(f"{method}: {len(poses)} poses equal trajectory_{method}.tum within {largest:.1e} m")
    check_rosbags_reader(bag_path, counts)
    count = check_wire_format(bag_path)
    print(f"rosbags: its reader opens the bag and decodes the same messages; all {count} encode again byte for byte with its ROS 2 Humble types")
    print("bag ok")


if __name__ == "__main__":
    try:
        main()
    except CheckFailed as failure:
        print(f"check failed: {failure}", file=sys.stderr)
        sys.exit(1)
