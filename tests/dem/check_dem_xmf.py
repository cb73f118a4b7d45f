"""dem.xmf opens in ParaView as the force-chain plots show the column: runs `dem_server run` on the column-in-box
scene and checks its dem.xmf against dem.h5.

- three temporal collections: balls (Polyvertex), contacts and walls (Polyline, two nodes a line);
- every DataItem names a dataset of dem.h5 with the dims and number type the XML states;
- per snapshot, the contact network has one line per contact of /contacts (normal and shear force on the line),
  its ball-ball lines join the two balls' centres and its wall lines end at the contact point;
- the walls' lines are the wall segments, with the segment forces on them.

Run with /usr/bin/python3 (h5py, numpy): check_dem_xmf.py DEM_SERVER SCENE WORK_DIR. Exit 0 when all holds.
"""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

NUMBER_KINDS = {("Float", "8"): "f8", ("Int", "8"): "i8", ("Int", "4"): "i4", ("UChar", "1"): "u1"}


def fail(message):
    print("check_dem_xmf: FAIL:", message)
    sys.exit(1)


def dataset_of(item, h5):
    _, path = item.text.strip().split(":", 1)
    if path not in h5:
        fail(f"DataItem names {path}, not in dem.h5")
    data = h5[path]
    dims = tuple(int(d) for d in item.get("Dimensions").split())
    if data.shape != dims:
        fail(f"{path}: XML dims {dims}, dataset {data.shape}")
    kind = NUMBER_KINDS[(item.get("NumberType"), item.get("Precision"))]
    if data.dtype.str[1:] != kind:
        fail(f"{path}: XML type {kind}, dataset {data.dtype}")
    return path, data[()]


def main():
    dem_server, scene, work = sys.argv[1:4]
    out = os.path.join(work, "dem_xmf_check")
    shutil.rmtree(out, ignore_errors=True)
    subprocess.run([dem_server, "run", scene, "--out", out, "--quiet"], check=True, timeout=300)
    root = ET.parse(os.path.join(out, "dem.xmf")).getroot()
    collections = {g.get("Name"): g for g in root.findall("Domain/Grid")}
    if sorted(collections) != ["balls", "contacts", "walls"]:
        fail(f"collections {sorted(collections)}")
    with h5py.File(os.path.join(out, "dem.h5"), "r") as h5:
        for item in root.iter("DataItem"):
            dataset_of(item, h5)
        steps = 0
        for grid in collections["contacts"].findall("Grid"):
            topology = grid.find("Topology")
            if topology.get("TopologyType") != "Polyline" or topology.get("NodesPerElement") != "2":
                fail("contacts: not a Polyline of two nodes")
            lines_path, lines = dataset_of(topology.find("DataItem"), h5)
            _, ends = dataset_of(grid.find("Geometry/DataItem"), h5)
            snapshot = lines_path.rsplit("/contacts/", 1)[0]
            contacts = h5[snapshot + "/contacts"]
            count = len(contacts["normal_force"])
            if len(lines) != count or int(topology.get("NumberOfElements")) != count:
                fail(f"{snapshot}: {len(lines)} lines for {count} contacts")
            names = {a.get("Name"): a for a in grid.findall("Attribute")}
            for name in ("normal_force", "shear_force"):
                if name not in names or names[name].get("Center") != "Cell":
                    fail(f"{snapshot}: no cell attribute {name} on the contact lines")
            ids = h5[snapshot + "/balls/id"][()]
            centres = h5[snapshot + "/balls/position"][()][:, :2]
            row = {int(i): k for k, i in enumerate(ids)}
            first, second = contacts["first"][()], contacts["second"][()]
            wall, point = contacts["with_wall"][()], contacts["point"][()]
            for k in range(count):
                a, b = ends[lines[k, 0]], ends[lines[k, 1]]
                if not np.array_equal(a, centres[row[int(first[k])]]):
                    fail(f"{snapshot}: line {k} does not start at its first ball's centre")
                other = point[k] if wall[k] else centres[row[int(second[k])]]
                if not np.array_equal(b, other):
                    fail(f"{snapshot}: line {k} does not end at the {'contact point' if wall[k] else 'second ball'}")
            steps += 1
        if steps == 0:
            fail("no snapshot with contacts")
        for grid in collections["walls"].findall("Grid"):
            lines_path, segments = dataset_of(grid.find("Topology/DataItem"), h5)
            snapshot = lines_path.rsplit("/walls/", 1)[0]
            if not np.array_equal(segments, h5[snapshot + "/walls/segment_nodes"][()]):
                fail(f"{snapshot}: wall lines are not the segments")
            if "force" not in {a.get("Name") for a in grid.findall("Attribute")}:
                fail(f"{snapshot}: no segment force on the wall lines")
    print(f"check_dem_xmf: ok ({steps} snapshots with a contact network)")


if __name__ == "__main__":
    main()
