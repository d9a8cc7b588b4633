# gdb script (run by tools/bench/pair_census): the instructions a granula_bench build executes
# for a run of consecutive neighbour pairs of the hexagon scene, one per line, each pair opened by
# a "### PAIR k" line. The scene is warmed up for 2,000 steps; the trace starts in the pair loop of
# the next step after PAIR_SKIP pairs. A pair starts at a prefetch that opens a run of them (the
# loop issues one run per pair, at each of the places that start a pair), so two builds are
# traced on the same pairs.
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


# The markers: the prefetches (the loop's prefetch of the lines the refresh writes next) in the
# code of the function that runs the pairs where the build has one: rows_avx2 (the kernel an AVX2 CPU runs, builds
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
# Every prefetch that opens a run of them: the loop may handle a pair at more than one place
# (builds from the two-pair law on: the first pair of two, then the second), each with its own
# prefetches.
listing = gdb.execute("disassemble %d" % start, to_string=True)
# (A run: prefetches at most three instructions apart; the loop's three come as two, an
# increment, then the third.)
markers, since = [], 1 << 30
for line in listing.splitlines():
    fields = line.split("\t")
    if len(fields) < 2 or not fields[0].strip().startswith(("0x", "=>")):
        continue
    since += 1
    if fields[1].strip().startswith("prefetch"):
        if since > 4:
            markers.append(int(fields[0].replace("=>", "").split()[0], 16))
        since = 0
if not markers:
    raise gdb.GdbError("pair_trace: no prefetch in the pair loop")
for m in markers:
    gdb.execute("break *%d" % m)
for _ in range(skip + 1): # the first skip pairs, whichever marker opens them
    gdb.execute("continue", to_string=True)
gdb.execute("delete")
with open(out_path, "w") as out:
    pairs = 0
    for _ in range(5000 * (count + 1)):
        if pc() in markers:
            pairs += 1
            out.write("### PAIR %d\n" % pairs)
            if pairs > count:
                break
        out.write("%x\t%s\n" % (pc(), arch.disassemble(pc())[0]["asm"]))
        gdb.execute("stepi", to_string=True)
gdb.execute("kill")
