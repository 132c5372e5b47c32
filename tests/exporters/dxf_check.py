"""Reads a DXF file with ezdxf (an independent reader) and prints a JSON summary for the tests:
the audit's errors and fixes, ezdxf's warnings while loading, the header units and version,
and every LWPOLYLINE, LINE and TEXT with its layer. Run with /usr/bin/python3 (Debian's ezdxf)."""
import json
import logging
import sys

import ezdxf


class Collect(logging.Handler):
    def __init__(self):
        super().__init__(logging.WARNING)
        self.messages = []

    def emit(self, record):
        self.messages.append(record.getMessage())


def main(path):
    collect = Collect()
    logging.getLogger("ezdxf").addHandler(collect)
    doc = ezdxf.readfile(path)
    auditor = doc.audit()
    out = {
        "acadver": doc.dxfversion,
        "insunits": doc.header.get("$INSUNITS", 0),
        "errors": [str(e.message) for e in auditor.errors],
        "fixes": [str(e.message) for e in auditor.fixes],
        "warnings": collect.messages,
        "layers": sorted(layer.dxf.name for layer in doc.layers),
        "polylines": [],
        "lines": [],
        "texts": [],
    }
    # Handles as written in the file (ezdxf adds objects of its own on loading).
    with open(path, encoding="cp1252") as f:
        lines = [line.strip() for line in f]
    handles = set()
    duplicate_handles = 0
    handseed = 0
    for i in range(0, len(lines) - 1, 2):
        code, value = lines[i], lines[i + 1]
        if code in ("5", "105") and not (i >= 2 and lines[i - 1] == "$HANDSEED"):
            if value in handles:
                duplicate_handles += 1
            handles.add(value)
        if code == "9" and value == "$HANDSEED":
            handseed = int(lines[i + 3], 16)
    out["duplicate_handles"] = duplicate_handles
    out["max_handle"] = max(int(h, 16) for h in handles) if handles else 0
    out["handseed"] = handseed
    for e in doc.modelspace():
        t = e.dxftype()
        if t == "LWPOLYLINE":
            pts = [[p[0], p[1]] for p in e.get_points("xy")]
            out["polylines"].append({"layer": e.dxf.layer, "closed": bool(e.closed), "points": pts})
        elif t == "LINE":
            out["lines"].append({"layer": e.dxf.layer,
                                 "start": [e.dxf.start.x, e.dxf.start.y],
                                 "end": [e.dxf.end.x, e.dxf.end.y]})
        elif t == "TEXT":
            p = e.dxf.align_point if e.dxf.halign != 0 else e.dxf.insert
            out["texts"].append({"layer": e.dxf.layer, "text": e.dxf.text,
                                 "position": [p.x, p.y], "height": e.dxf.height})
        else:
            out.setdefault("other", []).append(t)
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
