"""The pictures of a run folder (docs/plots.md): `python3 -m thinfsi.plot RUN_DIR`, or
scripts/plot_run.py.

    common    messages, the run's units, the free-stream reference
    fields    the contour pictures and the GIF (FieldPlotter)
    history   history.png: dt, forces, energies, interface speed, mid-point deflection
    plate     plate_profiles.png for a rigid plate in an inflow
    cli       the command line

Built on thinfsi.run; needs numpy, h5py and matplotlib (Pillow for the GIF).
"""

try:  # pictures are written to files: no display needed, whatever the machine's default backend
    import matplotlib

    matplotlib.use("Agg")
except ImportError:  # the command line says what is missing (thinfsi.interpreter)
    pass
