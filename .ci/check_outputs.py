"""Independent check of scara3d's trajectory files with NumPy: the .npy loads with
numpy.load, has the documented shape and dtype, and equals the CSV bit for bit."""
import csv
import sys

import numpy as np

npy_path, csv_path = sys.argv[1], sys.argv[2]
a = np.load(npy_path)
assert a.dtype == np.float64 and a.ndim == 2 and a.shape[1] == 27, (a.dtype, a.shape)
with open(csv_path, newline="") as f:
    rows = list(csv.reader(f))
header, body = rows[0], rows[1:]
assert header[:20] == ("t,s,x,y,z,vx,vy,vz,ax,ay,az,theta1,theta2,theta3,"
                       "omega1,omega2,omega3,alpha1,alpha2,alpha3").split(","), header
b = np.array([[float(x) for x in r] for r in body])
assert a.shape == b.shape, (a.shape, b.shape)
assert np.array_equal(a, b), "npy and csv differ"
assert np.isfinite(a).all()
print(f"outputs ok: {a.shape[0]} samples x {a.shape[1]} columns, npy == csv")
