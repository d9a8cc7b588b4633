# gdb script (run by tools/bench/pair_census): the instructions a granula_bench build executes
# for a run of consecutive neighbour pairs of the hexagon scene, one per line, each pair opened by
# a "### PAIR k" line. The scene is warmed up for 2,000 steps; the trace starts in the pair loop of
# the next step after PAIR_SKIP pairs. A pair starts where the loop's first prefetch of the
# partner stands (every build has one per pair), so two builds are traced on the same pairs.
#
# Environment: PAIR_TRACE_OUT (output file), PAIR_DATA (the scene's data file), PAIR_COUNT
# (pairs, default 16), PAIR_SKIP (default 300).
import os

import gdb

out_path = os.environ["PAIR_TRACE_OUT"]
data = os.environ["PAIR_DATA"]
count = int(os.environ.get("PAIR_COUNT", "16"))
skip = int(os.environ.get("PAIR_SKIP", "300"))

gdb.execute("set pagination off")
gdb.execute("set confirm off")
gdb.execute("set breakpoint pending off")
# PolygonShadowPair::compute_grains<true, false>: frictional, no contact table.
gdb.execute("break _ZN7granula17PolygonShadowPair14compute_grainsILb1ELb0EEEvd")
gdb.execute("run hex %s 3 1 > /dev/null" % data)
gdb.execute("ignore 1 2001")
gdb.execute("continue")
gdb.execute("delete")
arch = gdb.selected_frame().architecture()


def pc():
    return int(gdb.parse_and_eval("$pc"))


# The marker: the first prefetch (the loop's prefetch of the partner) in the code of the function
# that runs the pairs where the build has one: rows_avx2 (the kernel an AVX2 CPU runs, builds
# from df6ef62 on), rows, or row (builds before 18a1fb3); else in the loop's own code after its
# entry, where the breakpoint stopped.
start = pc()
listing = gdb.execute("info functions PolygonShadowPair::row", to_string=True)
names = ("PolygonShadowPair::rows_avx2<true, false>(", "PolygonShadowPair::rows<true, false>(",
         "PolygonShadowPair::row<true, false>(")
for name in names:
    found = [l.split()[0] for l in listing.splitlines()
             if l.strip().startswith("0x") and name in l]
    if found:
        start = int(found[0], 16)
        break
marker = None
for ins in arch.disassemble(start, start + 65536, 20000):
    if ins["asm"].startswith("prefetch"):
        marker = ins["addr"]
        break
if marker is None:
    raise gdb.GdbError("pair_trace: no prefetch in the pair loop")
gdb.execute("break *%d" % marker)
gdb.execute("ignore 2 %d" % skip)
gdb.execute("continue")
gdb.execute("delete")
with open(out_path, "w") as out:
    pairs = 0
    for _ in range(5000 * (count + 1)):
        if pc() == marker:
            pairs += 1
            out.write("### PAIR %d\n" % pairs)
            if pairs > count:
                break
        out.write("%x\t%s\n" % (pc(), arch.disassemble(pc())[0]["asm"]))
        gdb.execute("stepi", to_string=True)
gdb.execute("kill")
