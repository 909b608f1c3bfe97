#!/usr/bin/env python3
"""test_ecp5_outreg.py: scripts/ecp5_outreg.py on small hand-made Yosys JSON netlists (one
DP16KD whose port B read data feed flip-flops), one case per rule: what it must absorb, what it
must refuse. Stdlib only; exits non-zero on the first wrong decision. The equivalence of what it
absorbs is checked by simulation elsewhere (scripts/gatesim.sh's DP16KD model check,
scripts/ram_ceiling.sh)."""
import copy
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
PASS = os.path.join(HERE, "..", "..", "scripts", "ecp5_outreg.py")
CLK, CE, CE2, RST = 2, 3, 4, 5  # nets
DO = list(range(100, 118))      # DOB0..17
Q = list(range(200, 218))       # the flip-flops' Q


def ram(width=18):
    conn = {"CLKA": [CLK], "CLKB": [CLK], "RSTA": ["0"], "RSTB": ["0"], "OCEA": ["1"],
            "OCEB": ["1"], "CEA": ["1"], "CEB": ["1"], "WEA": ["1"], "WEB": ["0"]}
    dirs = {k: "input" for k in conn}
    for i in range(18):
        conn["DOB%d" % i] = [DO[i]]
        dirs["DOB%d" % i] = "output"
        conn["DOA%d" % i] = [300 + i]
        dirs["DOA%d" % i] = "output"
    w = format(width, "032b")
    return {"type": "DP16KD", "parameters": {"DATA_WIDTH_A": w, "DATA_WIDTH_B": w,
            "REGMODE_A": "NOREG", "REGMODE_B": "NOREG", "RESETMODE": "ASYNC", "GSR": "DISABLED",
            "CLKAMUX": "CLKA", "CLKBMUX": "CLKB"}, "port_directions": dirs, "connections": conn}


def ff(i, **over):
    p = {"CEMUX": "1 ", "CLKMUX": "CLK", "GSR": "DISABLED", "LSRMUX": "LSR", "REGSET": "RESET"}
    c = {"CLK": [CLK], "DI": [DO[i]], "LSR": ["0"], "Q": [Q[i]]}
    for k, v in over.items():
        (c if k in ("CLK", "DI", "LSR", "Q", "CE") else p)[k] = v
    d = {k: ("output" if k == "Q" else "input") for k in c}
    return {"type": "TRELLIS_FF", "parameters": p, "port_directions": d, "connections": c}


def netlist(nbits=18, width=18, ffover=None, extra=None):
    cells = {"r": ram(width)}
    for i in range(nbits):
        cells["f%d" % i] = ff(i, **((ffover or {}).get(i, {})))
    # the Q bits go to a LUT each (used), like a design would
    for i in range(nbits):
        cells["l%d" % i] = {"type": "LUT4", "parameters": {"INIT": "1010101010101010"},
                            "port_directions": {"A": "input", "Z": "output"},
                            "connections": {"A": [Q[i]], "Z": [400 + i]}}
    mod = {"attributes": {}, "ports": {"o": {"direction": "output", "bits": [400]}},
           "cells": cells, "netnames": {"q": {"hide_name": 0, "bits": Q[:nbits], "attributes": {}}}}
    if extra:
        extra(mod)
    return {"modules": {"top": mod}}


def run(nl):
    with tempfile.TemporaryDirectory() as d:
        i, o = os.path.join(d, "in.json"), os.path.join(d, "out.json")
        json.dump(nl, open(i, "w"))
        out = subprocess.run([sys.executable, PASS, i, o], check=True, capture_output=True,
                             text=True).stdout
        return out, json.load(open(o))


failures = 0


def case(name, nl, absorbed, why=None):
    global failures
    out, res = run(nl)
    line = [l for l in out.splitlines() if " port B: " in l or "36-bit" in l]
    got = bool(line) and ": absorbed " in line[0]
    ok = got == absorbed and (why is None or why in line[0])
    if absorbed and ok:
        m = res["modules"]["top"]
        r = m["cells"]["r"]
        n = sum(1 for c in m["cells"].values() if c["type"] == "TRELLIS_FF")
        ok = (r["parameters"]["REGMODE_B"] == "OUTREG" and n == 0 and
              all(r["connections"]["DOB%d" % i] == [Q[i]] for i in range(len(
                  [k for k in nl["modules"]["top"]["cells"] if k.startswith("f")]))))
        ok = ok and r["parameters"]["REGMODE_A"] == "NOREG"
        if ok and hasattr(case, "oce"):
            ok = r["connections"]["OCEB"] == [case.oce]
    if not absorbed:
        ok = ok and res == nl  # untouched
    print("%s: %s (%s)" % ("ok  " if ok else "FAIL", name, line[0] if line else out.strip()))
    failures += not ok


def set_ce(net):
    return {i: {"CEMUX": "CE", "CE": [net]} for i in range(18)}


case.oce = "1"
case("18 plain flip-flops", netlist(), True)
case("4 of 18 bits used", netlist(nbits=4, width=4), True)
case.oce = CE
case("one shared CE net -> OCEB", netlist(ffover=set_ce(CE)), True)
del case.oce
two = set_ce(CE)
two[5] = {"CEMUX": "CE", "CE": [CE2]}
case("two CE nets", netlist(ffover=two), False, "different clock enables")
case("CEMUX INV", netlist(ffover={3: {"CEMUX": "INV", "CE": [CE]}}), False, "CEMUX INV")
case("a synchronous reset (LSR net)", netlist(ffover={0: {"LSR": [RST]}}), False, "set/reset")
case("LSRMUX INV with LSR 0 (always in reset)", netlist(ffover={1: {"LSRMUX": "INV"}}), False,
     "set/reset")
case("REGSET SET (powers up 1)", netlist(ffover={2: {"REGSET": "SET"}}), False, "powers up at 1")
case("inverted clock", netlist(ffover={4: {"CLKMUX": "INV"}}), False, "not clocked")
case("another clock net", netlist(ffover={4: {"CLK": [CE2]}}), False, "not clocked")
case("CEMUX as a binary number (ambiguous)", netlist(ffover={0: {"CEMUX": "1"}}), False,
     "unexpected encoding")
case("36-bit mode", netlist(width=36), False, "36-bit")


def two_users(mod):
    mod["cells"]["x"] = {"type": "LUT4", "parameters": {}, "port_directions": {"B": "input",
                         "Z": "output"}, "connections": {"B": [DO[7]], "Z": [500]}}


case("a DO bit into a flip-flop and a LUT", netlist(extra=two_users), False, "drives 2 inputs")


def to_port(mod):
    mod["ports"]["p"] = {"direction": "output", "bits": [DO[3]]}


case("a DO bit on a module port too", netlist(extra=to_port), False, "drives 2 inputs")


def rst_used(mod):
    mod["cells"]["r"]["connections"]["RSTB"] = [RST]


case("RSTB used", netlist(extra=rst_used), False, "RSTB is used")


def gsr(mod):
    mod["cells"]["g"] = {"type": "GSR", "parameters": {}, "port_directions": {"GSR": "input"},
                         "connections": {"GSR": [RST]}}


case("a GSR cell in the module", netlist(extra=gsr), False, "GSR")


def init1(mod):
    mod["netnames"]["q"]["attributes"]["init"] = "1" + "0" * 17


case("init 1 on a Q net", netlist(extra=init1), False, "init 1")


def init0(mod):
    mod["netnames"]["q"]["attributes"]["init"] = "0" * 18


case("init 0 on the Q nets (cleared: the DP16KD drives them now)", netlist(extra=init0), True)


def already(mod):
    mod["cells"]["r"]["parameters"]["REGMODE_B"] = "OUTREG"


case("REGMODE_B already OUTREG", netlist(extra=already), False, "not NOREG")

print("test_ecp5_outreg: %d failures" % failures)
sys.exit(1 if failures else 0)
