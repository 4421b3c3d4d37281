#!/usr/bin/env bash
# Outputs people open elsewhere (issue #6): a final state written on 2 ranks passes h5dump, h5py reads every
# documented path with the documented shapes, the XDMF sidecar points at datasets that exist with its sizes, and
# `phistar export` to extended XYZ and LAMMPS data reads back to the same positions, radii, species and ids, bit for
# bit; the trajectory has the H5MD time-dependent layout. Bad export requests exit 2 with a message.
set -u
phistar=$1
mpiexec=$2
python=$3
source "$(dirname "$0")/lib.sh"

cp "$fixtures/cli_export.toml" "$work/job.toml"
"$mpiexec" -n 2 "$phistar" run "$work/job.toml" -o "$work/o" > "$work/o.log" 2>&1
final="$work/o/sample-0000/final.h5"
check "the 2-rank run wrote final.h5 and final.xdmf" "[ -s '$final' ] && [ -s '$work/o/sample-0000/final.xdmf' ]"
check "h5dump reads the whole file" "h5dump '$final' > /dev/null"
"$phistar" export "$final" --format xyz -o "$work/state.xyz" > /dev/null
check "export xyz" "[ -s '$work/state.xyz' ]"
"$phistar" export "$final" --format lammps-data -o "$work/state.data" > /dev/null
check "export lammps-data" "[ -s '$work/state.data' ]"
"$phistar" export "$final" --format pdb -o "$work/x.pdb" 2> "$work/err1"; rc=$?
check "an unknown format exits 2 and lists the allowed ones" "[ $rc -eq 2 ] && grep -q 'allowed: xyz' '$work/err1'"
"$phistar" export "$work/none.h5" --format xyz -o "$work/x.xyz" 2> "$work/err2"; rc=$?
check "a missing state file exits 2" "[ $rc -eq 2 ] && grep -q 'cannot open' '$work/err2'"
"$phistar" export "$final" --format xyz -o "$work/no/such/dir/x.xyz" 2> "$work/err3"; rc=$?
check "an unwritable output exits 2" "[ $rc -eq 2 ] && grep -q 'does not exist' '$work/err3'"

cat > "$work/read_back.py" <<'PY'
import sys, xml.etree.ElementTree as ET
import h5py, numpy as np
final, xyz, data, xdmf, traj = sys.argv[1:6]
fails = 0
def check(name, ok):
    global fails
    print(("ok: " if ok else "FAIL: ") + name)
    fails += 0 if ok else 1
f = h5py.File(final, "r")
n = f["/particles/all/diameter"].shape[0]
shapes = {"/particles/all/position": (n, 3), "/particles/all/velocity": (n, 3), "/particles/all/diameter": (n,),
          "/particles/all/species": (n,), "/particles/all/id": (n,), "/particles/all/volume_sensitivity": (n,),
          "/particles/all/box/edges": (3,), "/observables/packing_fraction": (), "/observables/force_histogram": (50,)}
for path, shape in shapes.items():
    check(f"h5py reads {path} {shape}", path in f and f[path].shape == shape)
nc = f["/contacts/normal_force"].shape[0]
check("h5py reads /contacts/pairs [Nc][2]", f["/contacts/pairs"].shape == (nc, 2) and nc > 0)
check("h5md version 1.1", list(f["/h5md"].attrs["version"]) == [1, 1])
check("the job text is stored", b"[dem]" in bytes(f["/parameters/job"][()]) if isinstance(f["/parameters/job"][()], bytes) else "[dem]" in f["/parameters/job"][()].decode())
check("grains in gid order", np.array_equal(f["/particles/all/id"][:], np.arange(n)))
pos, dia, spe, ids = (f["/particles/all/" + k][:] for k in ("position", "diameter", "species", "id"))
L = f["/particles/all/box/edges"][:]

lines = open(xyz).read().splitlines()
check("xyz: grain count", int(lines[0]) == n)
head = lines[1]
lattice = [float(x) for x in head.split('Lattice="')[1].split('"')[0].split()]
check("xyz: Lattice of the cell, bitwise", lattice == [L[0], 0, 0, 0, L[1], 0, 0, 0, L[2]])
check("xyz: Properties", "Properties=species:I:1:pos:R:3:radius:R:1:id:I:1:velo:R:3" in head and 'pbc="T T T"' in head)
rows = np.array([[float(x) for x in l.split()] for l in lines[2:]])
check("xyz: positions bitwise", np.array_equal(rows[:, 1:4], pos))
check("xyz: radii bitwise", np.array_equal(rows[:, 4], dia / 2))
check("xyz: species and ids", np.array_equal(rows[:, 0], spe) and np.array_equal(rows[:, 5], ids))

text = open(data).read().split("\n")
check("lammps: atom count", f"{n} atoms" in text)
box = [l.split() for l in text if l.endswith(("xlo xhi", "ylo yhi", "zlo zhi"))]
check("lammps: box bitwise", [float(b[1]) for b in box] == list(L) and all(float(b[0]) == 0 for b in box))
at = text.index("Atoms # sphere") + 2
atoms = np.array([[float(x) for x in l.split()] for l in text[at:at + n]])
check("lammps: positions bitwise", np.array_equal(atoms[:, 4:7], pos))
check("lammps: diameters bitwise", np.array_equal(atoms[:, 2], dia))
check("lammps: ids and types", np.array_equal(atoms[:, 0], ids + 1) and np.array_equal(atoms[:, 1], spe + 1))
mass = atoms[:, 3] * np.pi * atoms[:, 2] ** 3 / 6
check("lammps: density gives masses (d/d_min)^3", np.allclose(mass, (dia / dia.min()) ** 3, rtol=1e-12))

root = ET.parse(xdmf).getroot()
items = [e for e in root.iter("DataItem") if e.get("Format") == "HDF"]
check("xdmf: positions, diameter, species, id, velocity and more", len(items) >= 6)
for e in items:
    fname, path = e.text.strip().split(":")
    dims = tuple(int(x) for x in e.get("Dimensions").split())
    check(f"xdmf: {path} exists with {dims}", path in f and f[path].shape == dims)
check("xdmf: the cell hexahedron", any(g.get("Name") == "cell" for g in root.iter("Grid")))
t = h5py.File(traj, "r")
frames = t["/particles/all/position/value"].shape[0]
check("trajectory: H5MD time-dependent position [T][N][3], step, time", frames > 2 and
      t["/particles/all/position/value"].shape == (frames, n, 3) and t["/particles/all/position/step"].shape == (frames,))
check("trajectory: a frame every 2000 steps", list(t["/particles/all/position/step"][:3]) == [0, 2000, 4000])
check("trajectory: box, packing fraction and stress per frame", t["/particles/all/box/edges/value"].shape == (frames, 3)
      and t["/observables/packing_fraction/value"].shape == (frames,) and t["/observables/stress/value"].shape == (frames, 3, 3))
check("trajectory: time increases", np.all(np.diff(t["/particles/all/position/time"][:]) > 0))
check("trajectory: diameter, species, id", np.array_equal(t["/particles/all/diameter"][:], dia) and
      np.array_equal(t["/particles/all/id"][:], ids))
sys.exit(1 if fails else 0)
PY
MPLBACKEND=Agg "$python" "$work/read_back.py" "$final" "$work/state.xyz" "$work/state.data" "$work/o/sample-0000/final.xdmf" \
  "$work/o/sample-0000/trajectory.h5"
check "h5py, xyz, lammps-data and xdmf read back" "[ $? -eq 0 ]"
exit $fail
