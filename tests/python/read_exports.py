"""Reads popup's ROS 2 exports with independent readers and prints them as JSON.

    python read_exports.py TRAJ.mcap TRAJ.yaml GOAL.yaml

The MCAP file is read with the `mcap` package and its CDR message decoded by
`mcap-ros2-support` (from the schema in the file); the YAML files with PyYAML.
Prints {"mcap": {...}, "yaml": {...}, "goal": {...}}, each trajectory as
{"joint_names", "points": [{"positions", ..., "t"}]} plus the MCAP channel.
"""
import json
import sys

import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def point_dict(p, t):
    return {
        "positions": list(p["positions"]),
        "velocities": list(p["velocities"]),
        "accelerations": list(p["accelerations"]),
        "effort": list(p["effort"]),
        "t": t,
    }


def from_msg(msg):
    return {
        "joint_names": list(msg.joint_names),
        "frame_id": msg.header.frame_id,
        "points": [
            point_dict(
                {
                    "positions": p.positions,
                    "velocities": p.velocities,
                    "accelerations": p.accelerations,
                    "effort": p.effort,
                },
                [p.time_from_start.sec, p.time_from_start.nanosec],
            )
            for p in msg.points
        ],
    }


def from_yaml(d):
    return {
        "joint_names": d["joint_names"],
        "frame_id": d["header"]["frame_id"],
        "points": [
            point_dict(p, [p["time_from_start"]["sec"], p["time_from_start"]["nanosec"]])
            for p in d["points"]
        ],
    }


def main(mcap_path, yaml_path, goal_path):
    out = {}
    with open(mcap_path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        msgs = list(reader.iter_decoded_messages())
    if len(msgs) != 1:
        raise SystemExit(f"{mcap_path}: {len(msgs)} messages, expected 1")
    schema, channel, message, msg = msgs[0]
    out["mcap"] = from_msg(msg)
    out["mcap"]["profile"] = header.profile
    out["mcap"]["schema"] = schema.name
    out["mcap"]["topic"] = channel.topic
    out["mcap"]["encoding"] = channel.message_encoding
    out["mcap"]["metadata"] = dict(channel.metadata)
    with open(yaml_path) as f:
        out["yaml"] = from_yaml(yaml.safe_load(f))
    with open(goal_path) as f:
        out["goal"] = from_yaml(yaml.safe_load(f)["trajectory"])
    print(json.dumps(out))


if __name__ == "__main__":
    main(*sys.argv[1:4])
