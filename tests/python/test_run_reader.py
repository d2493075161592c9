#!/usr/bin/python3
"""thinfsi.run on a run folder written from known numbers (fake_run.py): every value read back
exactly, and each unreadable input refused with a message that names the file.

    test_run_reader.py PYTHON_DIR    (the folder holding the package thinfsi)
"""
import math
import os
import shutil
import sys
import tempfile

sys.path.insert(0, sys.argv[1])
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402

import fake_run  # noqa: E402
from thinfsi.run import Run, RunError  # noqa: E402


def refused(action, *words):
    try:
        action()
    except RunError as e:
        for w in words:
            assert w in str(e), (w, str(e))
        return
    raise AssertionError(f"no RunError (expected one saying {words})")


def main():
    tmp = tempfile.mkdtemp(prefix="thinfsi_run_reader_")
    try:
        run = Run(fake_run.write(os.path.join(tmp, "run")))
        assert run.summary == fake_run.SUMMARY

        h = run.history
        assert h.rows == 4 and list(h["phase"]) == ["held", "coupled", "coupled", "coupled"]
        assert list(h["limiter"]) == ["fluid", "interface", "interface", "output time"]
        assert list(h["dt"]) == [0.25, 0.0625, 0.0625, 0.125]
        assert h["dt_b"][0] == math.inf and h["dt_b"][1] == 0.0625
        assert math.isnan(h["residual"][1]) and h["residual"][0] == 0.5  # an empty cell is NaN
        assert list(h.coupled) == [False, True, True, True] and h.held.sum() == 1
        assert list(h["external_work"][h.coupled]) == [7.5, 9.0, 11.0]
        assert h.hold_time() == 0.25 and run.hold_time() == 0.25

        snaps = run.snapshots  # the .partial one is not listed
        assert [s.index for s in snaps] == [0, 1] and [s.time for s in snaps] == fake_run.TIMES
        assert [s.step for s in snaps] == [0, 10] and snaps[0].gamma == 1.4
        s = snaps[1]
        assert s.shape == (3, 4) and list(s.xc) == [0.25, 0.75, 1.25, 1.75]
        assert list(s.yc) == [0.5, 1.5, 2.5]
        assert np.array_equal(s.field("p"), fake_run.pressure(1)) and s.field("p")[2, 3] == 48.0
        f = s.fields(("rho", "u"))
        assert f["rho"].shape == (3, 4) and np.all(f["u"] == 2.0)
        assert np.array_equal(s.rod_points(), fake_run.rod(1))
        refused(lambda: s.field("phi"), "fields_000001.h5", "/fields/phi", "mach, p, rho, u, v")

        assert run.structure_indices() == [0, 1]
        o = run.structure_output(1)
        assert o.time == 0.25 and o.step == 10
        assert o.header == ["x", "y", "theta", "vx", "vy", "omega"]
        assert np.array_equal(o.points, fake_run.rod(1)) and np.all(o["vx"] == 0.4)
        assert run.structure_output(7) is None and run.structure_h5(0, ["rod/p_plus"]) is None
        assert [x.index for x in run.structure_outputs()] == [0, 1]

        # a membrane's file: "# time T step N" and its own columns
        with open(run.file("out_00002.structure.csv"), "w") as fh:
            fh.write("# time 0.5 step 20\nx,y,w,v\n1,2,0.5,0\n1,3,0.25,0\n")
        m = run.structure_output(2)
        assert m.time == 0.5 and m.step == 20 and list(m["w"]) == [0.5, 0.25]
        with open(run.file("out_00003.structure.csv"), "w") as fh:
            fh.write("# time 0.5 step 20\nx,y\n1,2\n1,oops\n")
        refused(lambda: run.structure_output(3), "out_00003.structure.csv", "line 4",
                "not a number")
        with open(run.file("out_00004.structure.csv"), "w") as fh:
            fh.write("# time 0.5 step 20\nnx,ny\n1,0\n")
        assert run.structure_output(4).points is None  # nothing to draw

        # what is missing is None; what cannot be read is refused, naming the file and the writer
        empty = Run(os.makedirs(os.path.join(tmp, "empty")) or os.path.join(tmp, "empty"))
        assert empty.summary is None and empty.history is None and empty.snapshots == []
        assert empty.hold_time() == 0.0
        with open(empty.file("summary.json"), "w") as fh:
            fh.write("{not json")
        refused(lambda: Run(empty.path).summary, "summary.json", "coordinator")
        with open(empty.file("fields_000000.h5"), "w") as fh:
            fh.write("not HDF5")
        refused(lambda: Run(empty.path).snapshots, "fields_000000.h5", "the fluid service writes")
        refused(lambda: Run(os.path.join(tmp, "nowhere")), "no folder", "deploy/launch.sh")
        refused(lambda: Run(run.file("history.csv")), "is a file")
    finally:
        shutil.rmtree(tmp)
    print("run reader: summary, history (4 steps), 2 snapshots and 3 structure files read back "
          "exactly; 6 bad inputs refused")


if __name__ == "__main__":
    main()
