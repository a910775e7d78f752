#!/usr/bin/env bash
# Outputs of tsgflow run (docs/outputs.md): the quantities' CSV files, results.h5 agreeing
# with trajectory.csv to the last printed digit, the VTK series (counts, times, values
# against the CSV), the output: block of a model, and a killed HDF5 run leaving a file
# that reads back up to its last row.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
py=/usr/bin/python3
model=$src/tests/cli/data/prism_water.yaml
q=positions,velocities,tensions,bar_forces,energy,contacts,fluid_forces,constraint_forces
"$bin" run "$model" -o C --t-end 0.3 --quantities $q --vtk --output-format csv --quiet
ok test $? -eq 0
for f in trajectory tensions bar_forces energy contacts fluid_forces constraint_forces; do
  ok test "$(wc -l < C/$f.csv)" -eq 32
done
ok grep -q '^t,s1,s2,s3,s4,s5,s6,s7,s8,s9$' C/tensions.csv
ok grep -q '^t,b1_fx,b1_fy,b1_fz,b2_fx' C/fluid_forces.csv
"$bin" run "$model" -o H --t-end 0.3 --quantities $q --output-format hdf5 --quiet
ok test $? -eq 0
ok test ! -e H/trajectory.csv
# the same run: every value of results.h5 is the double trajectory.csv prints (%.17g)
cat > agree.py <<'EOF'
import csv, sys, h5py, numpy as np
h = h5py.File("H/results.h5", "r")
rows = list(csv.reader(open("C/trajectory.csv")))[1:]
a = np.array([[float(x) for x in r] for r in rows])
T, N = h["/nodes/position"].shape[:2]
assert a.shape == (T, 1 + 6 * N), (a.shape, T, N)
assert (a[:, 0] == h["/time"][:]).all()
assert (a[:, 1:1 + 3 * N] == h["/nodes/position"][:].reshape(T, -1)).all()
assert (a[:, 1 + 3 * N:] == h["/nodes/velocity"][:].reshape(T, -1)).all()
t = np.array([[float(x) for x in r] for r in list(csv.reader(open("C/tensions.csv")))[1:]])
assert (t[:, 1:] == h["/strings/tension"][:]).all()
e = list(csv.reader(open("C/energy.csv")))
for j, name in enumerate(e[0][1:]):
    assert (np.array([float(r[j + 1]) for r in e[1:]]) == h["/energy/" + name][:]).all(), name
assert list(h["/nodes/id"][:]) == list(range(1, N + 1))
assert h["/nodes/position"].attrs["units"] in (b"m", "m")
for k in ("model", "tsgflow_version", "options", "units"):
    assert k in h.attrs, k
assert "prism" in str(h.attrs["model"]) or "ex1" in str(h.attrs["model"])
print("agree", T, N)
EOF
ok $py agree.py
# VTK: one frame per row, the times of the CSV, points and tensions equal to the CSV
cat > vtk.py <<'EOF'
import csv, xml.etree.ElementTree as ET
rows = [[float(x) for x in r] for r in list(csv.reader(open("C/trajectory.csv")))[1:]]
ten = [[float(x) for x in r] for r in list(csv.reader(open("C/tensions.csv")))[1:]]
pvd = ET.parse("C/run.pvd").getroot()
sets = [d for d in pvd.iter("DataSet") if d.get("part") == "0"]
assert len(sets) == len(rows), (len(sets), len(rows))
for k, d in enumerate(sets):
    assert float(d.get("timestep")) == rows[k][0]
    piece = ET.parse("C/" + d.get("file")).getroot().find("PolyData/Piece")
    assert piece.get("NumberOfPoints") == "6" and piece.get("NumberOfLines") == "12"
    pts = [float(x) for x in piece.find("Points/DataArray").text.split()]
    assert pts == rows[k][1:19], k
    arr = {a.get("Name"): a.text.split() for a in piece.iter("DataArray")}
    assert [float(x) for x in arr["velocity"]] == rows[k][19:37]
    assert arr["kind"] == ["0"] * 3 + ["1"] * 9
    assert [float(x) for x in arr["tension"][3:]] == ten[k][1:]
    assert arr["slack"][3:] == ["1" if x == 0 else "0" for x in ten[k][1:]]
    assert arr["connectivity"][:2] == ["0", "3"] and arr["offsets"][-1] == "24"
print("vtk", len(sets))
EOF
ok $py vtk.py
# the output: block of a model; the CLI overrides it
sed 's/^simulation: .*/simulation: {t_end: 0.1, output_dt: 0.01}\noutput: {format: csv, quantities: [positions, tensions], nodes: [4, 6], strings: [2], vtk: true}/' "$model" > sel.yaml
"$bin" run sel.yaml -o S --quiet; ok test $? -eq 0
ok grep -q '^t,n4_x,n4_y,n4_z,n6_x,n6_y,n6_z$' S/trajectory.csv
ok grep -q '^t,s2$' S/tensions.csv
ok test -f S/run.pvd
ok grep -q 'output: {format: csv, quantities: \[positions, tensions\], nodes: \[4, 6\], strings: \[2\], vtk: true}' S/model.yaml
sed 's/nodes: \[4, 6\]/nodes: [4, 9]/' sel.yaml > bad.yaml
"$bin" run bad.yaml -o B --quiet 2> bad.err; ok test $? -eq 2
ok grep -Eq '^bad.yaml:[0-9]+:[0-9]+: error: .*9' bad.err
"$bin" run "$model" -o Q --quantities positions,tension --quiet 2> q.err; ok test $? -eq 2
ok grep -q "unknown quantity 'tension'" q.err
# killed with SIGKILL part-way: results.h5 reads back up to its last flushed row
"$bin" run "$model" -o K --t-end 30 --output-format hdf5 --quiet & pid=$!
for i in $(seq 1 200); do
  [ -f K/results.h5 ] && [ "$(stat -c %s K/results.h5)" -gt 20000 ] && break; sleep 0.05
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
ok $py -c 'import h5py; h = h5py.File("K/results.h5", "r"); T = h["/time"].shape[0]; assert T > 1 and h["/nodes/position"].shape[0] >= T; print("killed", T)'
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
