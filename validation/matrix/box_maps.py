#!/usr/bin/python3
"""Box by box: the DEM's species-1 fraction at the end of its run against the continuum's steady one.

  /usr/bin/python3 validation/matrix/box_maps.py ID [ID ...]   (needs h5dump: hdf5-tools)

The DEM map is the snapshot its scene stores (/tumbler/boxes/final_concentration of
$MATRIX_WORK/ID.h5, written by run_dem.sh; one instant, so counting noise is in it), the continuum's
the final state of cases/matrix_ID.toml (/boxes/final_concentration). Both use the same boxes
(TumblerBoxGrid, 3 d1 squares in the surface frame); the script checks the centres agree. It shows
where each code puts the segregated species (which row, which column), which IS alone does not.
"""
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
WORK = os.environ.get("MATRIX_WORK", "/tmp/segflow_matrix_dem")


def h5(path, dset):
    out = subprocess.run(["h5dump", "-d", dset, "-y", "-w", "0", path], capture_output=True, text=True, check=True).stdout
    body = out[out.index("DATA {") + 6:]
    body = body[:body.index("}")]
    return [float(x) for x in re.findall(r"[-+0-9.eE]+", body)]


def main(ids):
    exe = os.path.join(ROOT, "build", "segflow")
    for pid in ids:
        dem = os.path.join(WORK, pid + ".h5")
        cx, cy, cd = (h5(dem, "/tumbler/boxes/" + k) for k in ("cx", "cy", "final_concentration"))
        out = f"/tmp/box_maps_{pid}.h5"
        subprocess.run([exe, "--case", os.path.join(ROOT, "cases", f"matrix_{pid}.toml"), "--quiet", "--out", out],
                       check=True, capture_output=True)
        kx, ky, kc = (h5(out, "/boxes/" + k) for k in ("centre_x", "centre_y", "final_concentration"))
        if len(kx) != len(cx) or any(abs(a - b) > 1e-6 for a, b in zip(cx + cy, kx + ky)):
            sys.exit(f"{pid}: the two codes' boxes differ")
        print(f"{pid}: species-1 fraction per box (x, depth in mm: DEM end snapshot / continuum)")
        for y in sorted(set(cy), reverse=True):
            cells = [f"{x * 1e3:+5.1f}: {d:.3f}/{c:.3f}" for x, yy, d, c in zip(cx, cy, cd, kc) if yy == y]
            print(f"  depth {-y * 1e3:4.1f}  " + "  ".join(cells))
        os.remove(out)


if __name__ == "__main__":
    main(sys.argv[1:] or ["s50_r17_f28", "s50_r17_f20", "s67_r17_f30"])
