# rotpatch::exporters — STEP, DXF, schedules, pictures.
