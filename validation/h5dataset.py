"""Reads one dataset of an HDF5 file as a flat numpy array through h5dump (hdf5-tools), so the
validation scripts need no h5py. Used by validation/matrix/msd.py and validation/fit/concentration.py."""
import os
import subprocess
import tempfile

import numpy as np


def dataset(path, name):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "d.txt")
        subprocess.run(["h5dump", "-y", "-w", "0", "-m", "%.12g", "-o", out, "-d", name, path], check=True,
                       stdout=subprocess.DEVNULL)
        text = open(out).read()
    return np.array([float(v) for v in text.replace("\n", ",").split(",") if v.strip()])
