#!/usr/bin/python3
"""Makes the extreme states of the stability cases from a particle file.

edit.py IN.h5 OUT.h5 approach U   particles 0 and 1 move towards each other
                                  along x at +U and -U m/s
edit.py IN.h5 OUT.h5 far D        the last particle is moved D m along +x
edit.py IN.h5 OUT.h5 fast U       the last particle gets velocity (U, 0, 0) m/s

It copies IN and rewrites the datasets in place, so every attribute,
/parameters and /provenance stay as they are (the edit is not recorded).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dustsph.edit import edit  # noqa: E402

src, dst, what, value = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
if what not in ("approach", "far", "fast"):
    sys.exit("edit.py: unknown edit " + what)
with edit(dst, copy_from=src) as f:
    if what == "approach":
        vv = f.get("particles/velocity")
        vv[0], vv[1] = [value, 0, 0], [-value, 0, 0]
        f.put("particles/velocity", vv)
    elif what == "far":
        xx = f.get("particles/position")
        xx[-1, 0] += value
        f.put("particles/position", xx)
    else:
        vv = f.get("particles/velocity")
        vv[-1] = [value, 0, 0]
        f.put("particles/velocity", vv)
