# rotpatch::fabrication — parts, congruence classes, space frames, panel surfaces.
