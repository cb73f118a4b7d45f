"""Parses the XDMF files written by common_xdmf_example and checks them against the HDF5 file.

Run with /usr/bin/python3 (xml.etree from the standard library; h5py from Debian's python3-h5py, which
scripts/setup.sh installs: without it the check fails rather than compare the XML with nothing).
Exit status 0 when every check holds, 1 otherwise.
"""
import os
import sys
import xml.etree.ElementTree as ET

NUMBER_KINDS = {("Float", "8"): "f8", ("Int", "8"): "i8", ("Int", "4"): "i4", ("UChar", "1"): "u1"}


def fail(message):
    print("check_xdmf: FAIL:", message)
    sys.exit(1)


def check_file(folder, name, topology, steps, h5):
    root = ET.parse(os.path.join(folder, name)).getroot()  # raises on malformed XML
    if root.tag != "Xdmf" or root.get("Version") != "3.0":
        fail(f"{name}: root is {root.tag} version {root.get('Version')}")
    collection = root.find("Domain/Grid")
    if collection is None or collection.get("GridType") != "Collection" or collection.get("CollectionType") != "Temporal":
        fail(f"{name}: no temporal collection")
    grids = collection.findall("Grid")
    if len(grids) != steps:
        fail(f"{name}: {len(grids)} steps, expected {steps}")
    times = []
    for grid in grids:
        times.append(float(grid.find("Time").get("Value")))
        topo = grid.find("Topology")
        if topo is None or topo.get("TopologyType") != topology:
            fail(f"{name}: topology {None if topo is None else topo.get('TopologyType')}")
        geometry = grid.find("Geometry")
        if geometry is None or geometry.get("GeometryType") not in ("XY", "XYZ"):
            fail(f"{name}: geometry missing")
        points = int(geometry.find("DataItem").get("Dimensions").split()[0])
        cells = int(topo.get("NumberOfElements"))
        if topology == "Polyvertex" and cells != points:
            fail(f"{name}: {cells} vertices for {points} points")
        for item in grid.iter("DataItem"):
            file_name, dataset = item.text.strip().split(":", 1)
            dims = tuple(int(d) for d in item.get("Dimensions").split())
            kind = NUMBER_KINDS[(item.get("NumberType"), item.get("Precision"))]
            if not os.path.exists(os.path.join(folder, file_name)):
                fail(f"{name}: data file {file_name} missing")
            if dataset not in h5:
                fail(f"{name}: dataset {dataset} missing in {file_name}")
            if h5[dataset].shape != dims:
                fail(f"{name}: {dataset} has shape {h5[dataset].shape}, XML says {dims}")
            if h5[dataset].dtype.str[1:] != kind:
                fail(f"{name}: {dataset} has type {h5[dataset].dtype}, XML says {kind}")
        for attribute in grid.findall("Attribute"):
            rows = int(attribute.find("DataItem").get("Dimensions").split()[0])
            expected = points if attribute.get("Center") == "Node" else cells
            if rows != expected:
                fail(f"{name}: attribute {attribute.get('Name')} has {rows} rows, grid has {expected}")
        if topology == "Quadrilateral":
            quads = h5[grid.find("Topology/DataItem").text.split(":", 1)[1]][()]
            if quads.min() < 0 or quads.max() >= points:
                fail(f"{name}: connectivity outside 0..{points - 1}")
    if times != sorted(times):
        fail(f"{name}: times not increasing: {times}")


def main():
    folder = sys.argv[1]
    try:
        import h5py  # noqa: PLC0415 (imported here so that its absence is reported as a failed check)
    except ImportError as e:
        fail(f"h5py is needed to compare the XDMF files with the HDF5 file ({e}); scripts/setup.sh installs it")
    h5 = h5py.File(os.path.join(folder, "example.h5"), "r")
    check_file(folder, "particles.xmf", "Polyvertex", 3, h5)
    check_file(folder, "grid.xmf", "Quadrilateral", 3, h5)
    print("check_xdmf: 2 passed, 0 failed")


if __name__ == "__main__":
    main()
