"""Fetch the robot descriptions of example-robot-data 6.0.0 from PyPI (its
wheel, SHA-256 checked) and extract the UR5, Panda and Kinova descriptions
with their meshes under DEST, unedited, in the wheel's own ROS 2 prefix
layout: DEST/cmeel.prefix/share/example-robot-data/...

usage: python3 fetch.py CACHE_DIR DEST
"""
import hashlib
import pathlib
import shutil
import subprocess
import sys
import tempfile
import zipfile

WHEEL = "example_robot_data-6.0.0-0-py3-none-any.whl"
SHA256 = "424092a8093411ac2cd4ccc0572382bfc6b5eb4833aa984ef5e671dd67cd0a6e"
PREFIX = "cmeel.prefix/share/example-robot-data/"
WANTED = [
    "package.xml",
    "robots/ur_description/urdf/ur5_robot.urdf",
    "robots/ur_description/meshes/ur5/",
    "robots/panda_description/",
    "robots/kinova_description/robots/kinova.urdf",
    "robots/kinova_description/meshes/",
]


def main():
    cache, dest = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    wheel = cache / WHEEL
    if not wheel.exists():
        cache.mkdir(parents=True, exist_ok=True)
        part = pathlib.Path(tempfile.mkdtemp(prefix="download.", dir=cache))
        try:
            subprocess.run(
                [sys.executable, "-m", "pip", "download", "--quiet", "--no-deps",
                 "example-robot-data==6.0.0", "-d", str(part)],
                check=True,
            )
            (part / WHEEL).replace(wheel)
        finally:
            shutil.rmtree(part, ignore_errors=True)
    digest = hashlib.sha256(wheel.read_bytes()).hexdigest()
    if digest != SHA256:
        sys.exit(f"{wheel}: SHA-256 {digest}, expected {SHA256}")
    # Extract beside DEST and rename: DEST is whole or absent, also when
    # another process fetches at the same time (the first rename wins).
    dest.parent.mkdir(parents=True, exist_ok=True)
    staged = pathlib.Path(tempfile.mkdtemp(prefix=dest.name + ".", dir=dest.parent))
    try:
        with zipfile.ZipFile(wheel) as z:
            names = [n for n in z.namelist()
                     if any(n.startswith(PREFIX + w) for w in WANTED)]
            for n in names:
                z.extract(n, staged)
        marker = pathlib.Path(PREFIX) / WANTED[4]
        if dest.exists() and not (dest / marker).is_file():
            shutil.rmtree(dest)  # a partial extraction of an older version of this script
        try:
            staged.rename(dest)
        except OSError:
            if not (dest / marker).is_file():
                raise
    finally:
        shutil.rmtree(staged, ignore_errors=True)
    print(len(names))


if __name__ == "__main__":
    main()
