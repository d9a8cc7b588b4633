#!/usr/bin/python3
"""The longest chain of dependences through a straight-line x86-64 trace (AT&T syntax, one
instruction per line, branches removed): what a pair of the hexagon scene waits on when the
core's window cannot overlap it with the next pair (doc/validation/benchmark.md, sixteenth pass).

    tools/bench/pair_chain.py TRACE.s [--list]

A rough model: register dependences and store-to-load dependences through the same stack slot
(the text of the address, %rsp-based), with Ice Lake latencies rounded (loads 5 cycles, floating
point add, multiply, min and max 4, division 13, compares 3-4, blends 2, moves between vector
and integer registers 3, the rest 1). It ignores ports, the window's size and memory other than
the stack, so it ranks chains, it does not time them; llvm-mca (tools/bench/pair_census) models
the resources. Prints the chain's length in cycles and, with --list, its instructions (index in
the trace, cycle at which each completes, the instruction).
"""
import re
import sys

ALIASES = {"eax": "rax", "ax": "rax", "al": "rax", "ebx": "rbx", "bx": "rbx", "bl": "rbx",
           "ecx": "rcx", "cx": "rcx", "cl": "rcx", "edx": "rdx", "dx": "rdx", "dl": "rdx",
           "esi": "rsi", "si": "rsi", "sil": "rsi", "edi": "rdi", "di": "rdi", "dil": "rdi",
           "ebp": "rbp", "bpl": "rbp", "esp": "rsp"}
WRITES_FLAGS = ("add", "sub", "and", "or", "xor", "test", "cmp", "neg", "shl", "shr", "sar",
                "inc", "dec", "sbb", "adc", "bt", "vcomis", "vucomis", "comis", "ucomis")
READS_FLAGS = ("cmov", "set", "sbb", "adc")


def register(name):
    """The architectural register a name (with its %) is part of."""
    name = name[1:]
    if name in ALIASES:
        return ALIASES[name]
    m = re.match(r"r(\d+)[dwb]?$", name)
    if m:
        return "r" + m.group(1)
    m = re.match(r"[xyz]mm(\d+)$", name)
    return "xmm" + m.group(1) if m else name


def latency(op, loads):
    if re.match(r"v?(add|sub|mul|min|max)[sp]d", op):
        cycles = 4
    elif re.match(r"v?div", op):
        cycles = 13
    elif re.match(r"v?sqrt", op):
        cycles = 15
    elif re.match(r"v?u?comisd", op):
        cycles = 3
    elif op.startswith("vcmp"):
        cycles = 4
    elif op.startswith(("vpblendvb", "vblendv")):
        cycles = 2
    elif op in ("vmovq", "vpextrq", "movq") and not loads:
        cycles = 3
    elif op.startswith("imul"):
        cycles = 3
    else:
        cycles = 1
    return cycles + (5 if loads else 0)


def chain(instructions):
    """(length, [(index, completion cycle)]) of the longest chain."""
    ready = {}  # register -> (cycle, index of its producer)
    slots = {}  # stack slot -> (cycle, index of its store)
    flags = (0, -1)
    done, producer = [], []
    for k, asm in enumerate(instructions):
        op = asm.split()[0]
        text = asm[len(op):].strip()
        operands = [p.strip() for p in re.split(r",(?![^(]*\))", text)] if text else []
        compare = op.startswith(("cmp", "test", "vcomis", "vucomis", "comis", "ucomis"))
        sources, targets, stored = [], [], None
        loads = False
        for index, operand in enumerate(operands):
            regs = [register(r) for r in re.findall(r"%[a-z0-9]+", operand)]
            last = index == len(operands) - 1 and len(operands) > 1 and not compare
            if "(" in operand:
                sources += regs  # the address
                if op.startswith(("lea", "prefetch")):
                    continue
                if last:
                    stored = operand
                    if op.startswith(("add", "sub", "or", "and", "xor")):
                        loads = True
                        sources.append(("slot", operand))
                else:
                    loads = True
                    sources.append(("slot", operand))
            elif last:
                targets += regs
                # two-operand forms read their destination too (VEX ones do not)
                if op.startswith("cmov") or not op.startswith(("v", "mov", "lea", "set", "cvt")):
                    sources += regs
            else:
                sources += regs
        if len(operands) >= 2 and len(set(operands)) == 1 and op.startswith(("xor", "sub", "vpxor")):
            sources = []  # zero idioms
        if op.startswith(("vxorpd", "vpxor")) and len(operands) == 3 and operands[0] == operands[1]:
            sources = []
        start, before = 0, -1
        for s in sources:
            if isinstance(s, tuple):
                entry = slots.get(s[1]) if "%rsp" in s[1] else None
            else:
                entry = None if s in ("rsp", "rip") else ready.get(s)
            if entry and entry[0] > start:
                start, before = entry
        if op.startswith(READS_FLAGS) and flags[0] > start:
            start, before = flags
        finish = start + latency(op, loads)
        done.append(finish)
        producer.append(before)
        for t in targets:
            ready[t] = (finish, k)
        if op.startswith(WRITES_FLAGS):
            flags = (finish, k)
        if stored and "%rsp" in stored:
            slots[stored] = (finish, k)
    if not done:
        return 0, []
    k = max(range(len(done)), key=lambda m: done[m])
    path = []
    while k >= 0:
        path.append((k, done[k]))
        k = producer[k]
    path.reverse()
    return path[-1][1], path


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    instructions = [l.strip() for l in open(sys.argv[1]) if l.strip()]
    length, path = chain(instructions)
    print("chain: %d cycles, %d of the %d instructions" % (length, len(path), len(instructions)))
    if "--list" in sys.argv:
        for k, cycle in path:
            print("%5d %5d  %s" % (k, cycle, instructions[k]))


if __name__ == "__main__":
    try:
        main()
    except BrokenPipeError:  # output cut short by a pager or head
        sys.stderr.close()
