# Opens a run's XDMF sidecar in ParaView (run by pvpython) and checks that every frame shows as
# many points as the dump sidecar, written from the frames themselves, has beads in that frame.
# Usage: pvpython paraview_xdmf_check.py RUN.xdmf RUN.dump
import sys

from paraview import simple


def dump_counts(path):
    counts = []
    with open(path) as dump:
        lines = iter(dump)
        for line in lines:
            if line.strip() == "ITEM: NUMBER OF ATOMS":
                counts.append(int(next(lines)))
    return [c for c in counts if c > 0]  # the XDMF leaves out a frame before the first bead


def main(xdmf, dump):
    reader = simple.OpenDataFile(xdmf)
    if reader is None:
        sys.exit("paraview_xdmf_check: error: ParaView cannot open " + xdmf)
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    counts = []
    for t in times:
        reader.UpdatePipeline(t)
        counts.append(reader.GetDataInformation().GetNumberOfPoints())
    print("reader:", reader.GetXMLName())
    for t, n in zip(times, counts):
        print("t = %g tau: %d points" % (t, n))
    expected = dump_counts(dump)
    if counts != expected:
        sys.exit("paraview_xdmf_check: error: points per frame %s, the dump has %s" % (counts, expected))
    print("points per frame match the dump's beads per frame (%d frames, %d to %d points)"
          % (len(counts), min(counts), max(counts)))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: pvpython paraview_xdmf_check.py RUN.xdmf RUN.dump")
    main(sys.argv[1], sys.argv[2])
