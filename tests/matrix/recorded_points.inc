// Written by validation/matrix/coarse_grids.py; do not edit (re-run it after a deliberate change).
const Recorded kRecordedPoints[] = {
    {"gs_r10_f50", 16, 0.300857, 0.303086, 0.323299},
};
