#!/usr/bin/env python3
"""Reads a triangle mesh (OBJ) with numpy, approximates it by rotational patches, makes the
congruent parts and prints the schedule's totals.

    rotpatch example canopy --out canopy.obj            # a test surface, in metres
    PYTHONPATH=build/python python3 python/examples/run_and_fabricate.py canopy.obj --units m
"""
import argparse
import sys

import numpy as np

import rotpatch


def read_obj(path):
    """Vertices (n, 3) and triangles (m, 3) of an OBJ file ('v' and 'f' lines; polygons are fanned)."""
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            tag, _, rest = line.partition(" ")
            if tag == "v":
                vertices.append(rest.split()[:3])
            elif tag == "f":
                idx = [int(t.split("/")[0]) - 1 for t in rest.split()]
                faces.extend([idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1))
    return np.array(vertices, dtype=np.float64), np.array(faces, dtype=np.int64)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh")
    parser.add_argument("--units", default="mm", help="unit of the mesh: m, cm or mm")
    parser.add_argument("--tolerance", default="1%",
                        help='closeness wanted: "1%%" of the diagonal, "20mm", ... (as the CLI)')
    args = parser.parse_args()

    V, F = read_obj(args.mesh)
    result = rotpatch.run(V, F, tolerance=args.tolerance, units=args.units, name=args.mesh)
    report = result.report
    print(f"{args.mesh}: {len(V)} vertices, {len(F)} triangles -> {report['n_p']} patches, "
          f"{report['n_f']} quads in {report['k_f']} rows (r = {report['r']:.3f}), "
          f"Hausdorff {report['deviation']['hausdorff']:.2%} of the diagonal")

    fab = rotpatch.fabricate(result)  # in the run's units
    ok, check = rotpatch.verify(fab)
    t = fab.totals
    print(f"panels {t['panels']} in {t['panel_classes']} classes, nodes {t['nodes']} in "
          f"{t['node_classes']}, beams {t['beams']} in {t['beam_classes']}")
    print(f"panel area {t['panel_area_m2']:.2f} m2, beam length {t['beam_length_m']:.2f} m, "
          f"web length {t['web_length_m']:.2f} m")
    print(f"congruence {'verified' if ok else 'FAILED'}: {check['members_checked']} members, "
          f"largest residual {check['max_residual_mm']:.3g} mm")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
