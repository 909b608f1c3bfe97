#!/usr/bin/env python3
"""ecp5_outreg.py IN.json OUT.json: moves a fabric register into a DP16KD's output register.

A flow step between Yosys `synth_ecp5` and nextpnr-ecp5, because Yosys (0.23 and 0.70) maps
every inferred RAM to a DP16KD with REGMODE NOREG and never uses the block's output register
(YosysHQ/yosys#5814), whose 4.26 ns clock-to-output (speed 8) then starts every path from a
RAM's read data. Where the RTL already registers the read data a second time in the fabric
(`q <= rdata` after bs_sdp_ram's own registered read), that second register can be the
DP16KD's output register instead: REGMODE_x = "OUTREG", OCEx = the register's clock enable.

For every DP16KD port (A and B) in REGMODE NOREG the register is absorbed only if all of this
holds (anything else is left alone, and the reason printed):
  - the block is not in the 36-bit mode (DATA_WIDTH 36: there the read data of port B comes out
    on DOA and DOB and DOA's output register follows REGMODE_A, so the two ports are not
    independent; not handled);
  - RSTx is the constant 0 (with OUTREG the reset would clear the output register too) and
    CLKxMUX is "CLKx" (not inverted); the module has no GSR / SGSR cell (then nothing but the
    configuration resets a flip-flop, and GSR settings do not matter);
  - the port has at least one used DO bit, and every used DO bit drives exactly one thing,
    the DI input of a TRELLIS_FF (not a module port, not a second cell input);
  - each such flip-flop: CLK on the port's clock net with CLKMUX "CLK"; LSR inactive (LSRMUX
    "LSR" with LSR unconnected or constant 0; LSRMODE "LSR"); REGSET "RESET", so that it powers
    up at 0 as the DP16KD's output register does (no `init` other than 0 / x on its Q either);
    CEMUX "1" (always loads) or "CE" (loads when CE is 1);
  - all of them share one clock enable (the constant 1 or one net); it becomes OCEx.
Then REGMODE_x = "OUTREG", OCEx = that clock enable, each flip-flop's Q net is driven by the DO
bit that fed it, and the flip-flops are deleted. DO bits that nothing reads are left as they
are (they are outputs no cell reads, before and after).

Why that is equivalent (cycle for cycle, from power-up): the flip-flop loads DO (the DP16KD's
read latch) at every rising clock with CE = 1 and holds otherwise, starting at 0; the output
register (REGMODE OUTREG) loads the same read latch at every rising clock of the port with
OCE = 1 and holds otherwise, starting at 0, and with RST tied to 0 nothing else changes it
(as Lattice's own simulation models of the EBR with OCE behave: output register `if (OCE) q <=
RST ? 0 : latch`, plus an immediate clear under RESETMODE ASYNC; testbenches/synth/dp16kd_sim.v
models the same, and scripts/gatesim.sh checks it against the RTL through this pass). A
register with a reset is refused although RST exists: RST also clears the read latch, which the
fabric register's reset does not, and under RESETMODE SYNC it acts only with OCE 1, while the
flip-flop's LSR acts over its CE.

Yosys JSON: connections are lists of bit numbers (ints) or the constants "0", "1", "x", "z";
a parameter is a string of 0/1/x/z digits (a binary number, MSB first) or, when it is a string,
the text (with one trailing space appended when the text itself looks like binary digits, so
CEMUX "1" reads "1 "). Both are decoded below before any comparison.
"""
import json
import sys
from collections import defaultdict

FF_DEFAULTS = {"GSR": "ENABLED", "CEMUX": "1", "CLKMUX": "CLK", "LSRMUX": "LSR",
               "SRMODE": "LSR_OVER_CE", "REGSET": "RESET", "LSRMODE": "LSR"}


def param(cell, name, default=None):
    """(kind, value): ("str", text) for a string parameter, ("bin", int or None if x/z) for a
    binary one, ("str", default) if absent."""
    if name not in cell.get("parameters", {}):
        return ("str", default)
    v = cell["parameters"][name]
    if isinstance(v, int):
        return ("bin", v)
    if v.endswith(" ") and set(v[:-1]) <= set("01xz"):
        return ("str", v[:-1])  # text that looks like binary digits, marked by the space
    if v and set(v) <= set("01xz"):
        return ("bin", int(v, 2) if set(v) <= set("01") else None)
    return ("str", v)


def str_param(cell, name, default):
    kind, v = param(cell, name, default)
    return v if kind == "str" else None  # None: a binary value where text is expected


def int_param(cell, name, default):
    kind, v = param(cell, name, None)
    if kind == "str" and v is None:
        return default
    if kind == "bin":
        return v
    try:
        return int(v)
    except (TypeError, ValueError):
        return None


def one_bit(cell, pin):
    """The single bit on a pin (int net or "0"/"1"/"x"/"z"), None if unconnected."""
    bits = cell.get("connections", {}).get(pin)
    if not bits:
        return None
    return bits[0]


def process_module(mname, module, log):
    cells = module.get("cells", {})
    # users of every net bit: (cell name, pin) for cell inputs, ("<port>", name) for outputs
    users = defaultdict(list)
    for cname, c in cells.items():
        dirs = c.get("port_directions", {})
        for pin, bits in c.get("connections", {}).items():
            if dirs.get(pin) != "output":  # inputs (and inout: counted as a use)
                for b in bits:
                    if isinstance(b, int):
                        users[b].append((cname, pin))
    for pname, p in module.get("ports", {}).items():
        if p.get("direction") != "input":
            for b in p.get("bits", []):
                if isinstance(b, int):
                    users[b].append(("<port>", pname))
    has_gsr = any(c["type"] in ("GSR", "SGSR") for c in cells.values())

    absorbed_ports = read_ports = 0
    rams = sorted(n for n, c in cells.items() if c["type"] == "DP16KD")
    to_delete = []
    init_fix = []  # Q bits whose `init` attribute is cleared to x
    for rname in rams:
        ram = cells[rname]
        widths = (int_param(ram, "DATA_WIDTH_A", 18), int_param(ram, "DATA_WIDTH_B", 18))
        for port in "AB":
            tag = "%s port %s" % (rname, port)
            if 36 in widths or None in widths:
                # the 36-bit mode has one read port (B) whose data leaves on DOA and DOB
                if port == "A":
                    read_ports += 1
                    log.append("%s: not absorbed: DATA_WIDTH %s/%s (the 36-bit mode, one read "
                               "port on DOA and DOB, is not handled)" % (rname, widths[0], widths[1]))
                continue
            dos = [("DO%s%d" % (port, i), one_bit(ram, "DO%s%d" % (port, i))) for i in range(18)]
            used = [(pin, b) for pin, b in dos if isinstance(b, int) and users.get(b)]
            if not used:
                log.append("%s: not absorbed: no used read data" % tag)
                continue
            read_ports += 1
            regmode = str_param(ram, "REGMODE_" + port, "NOREG")
            if regmode != "NOREG":
                log.append("%s: not absorbed: REGMODE_%s is %r, not NOREG" % (tag, port, regmode))
                continue
            if has_gsr:
                log.append("%s: not absorbed: the module has a GSR/SGSR cell" % tag)
                continue
            rst = one_bit(ram, "RST" + port)
            if rst not in ("0", None):
                log.append("%s: not absorbed: RST%s is used (%r); with OUTREG it would also "
                           "clear the output register" % (tag, port, rst))
                continue
            if str_param(ram, "CLK%sMUX" % port, "CLK" + port) != "CLK" + port:
                log.append("%s: not absorbed: CLK%sMUX is not CLK%s" % (tag, port, port))
                continue
            clk = one_bit(ram, "CLK" + port)
            if not isinstance(clk, int):
                log.append("%s: not absorbed: CLK%s is not a net" % (tag, port))
                continue
            why, ffs, ce = None, [], None
            for pin, b in used:
                u = users[b]
                if len(u) != 1:
                    why = "%s drives %d inputs (%s)" % (pin, len(u), ", ".join(
                        "%s.%s" % (cells[n]["type"], p) if n in cells else "module port " + p
                        for n, p in u[:4]))
                    break
                fname, fpin = u[0]
                ff = cells.get(fname)
                if ff is None:
                    why = "%s drives the module port %s" % (pin, fpin)
                    break
                if ff["type"] != "TRELLIS_FF" or fpin != "DI":
                    why = "%s drives %s.%s, not a TRELLIS_FF's DI" % (pin, ff["type"], fpin)
                    break
                p = {k: str_param(ff, k, d) for k, d in FF_DEFAULTS.items()}
                if None in p.values():
                    why = "flip-flop %s has a parameter in an unexpected encoding" % fname
                    break
                if one_bit(ff, "CLK") != clk or p["CLKMUX"] != "CLK":
                    why = "flip-flop %s is not clocked by CLK%s's net, positive edge" % (fname, port)
                    break
                if p["LSRMUX"] != "LSR" or one_bit(ff, "LSR") not in ("0", None) \
                        or p["LSRMODE"] != "LSR":
                    why = "flip-flop %s has a set/reset (LSR %r, LSRMUX %s, LSRMODE %s)" % (
                        fname, one_bit(ff, "LSR"), p["LSRMUX"], p["LSRMODE"])
                    break
                if p["REGSET"] != "RESET":
                    why = ("flip-flop %s powers up at 1 (REGSET %s), the output register at 0"
                           % (fname, p["REGSET"]))
                    break
                if p["CEMUX"] == "1":
                    fce = "1"
                elif p["CEMUX"] == "CE":
                    fce = one_bit(ff, "CE")
                    if fce is None or fce in ("x", "z"):
                        why = "flip-flop %s has CEMUX CE and no CE net" % fname
                        break
                else:
                    why = "flip-flop %s has CEMUX %s" % (fname, p["CEMUX"])
                    break
                if fce == "0":
                    why = "flip-flop %s never loads (CE 0)" % fname
                    break
                if ce is None:
                    ce = fce
                elif ce != fce:
                    why = "the flip-flops have different clock enables"
                    break
                q = one_bit(ff, "Q")
                if not isinstance(q, int) or len(ff["connections"].get("Q", [])) != 1:
                    why = "flip-flop %s has no Q net" % fname
                    break
                ffs.append((pin, fname, q))
            port_init_fix = []
            if why is None:
                # an `init` attribute on a Q net must agree with the power-up value 0
                qbits = {q for _, _, q in ffs}
                for nname, net in module.get("netnames", {}).items():
                    init = net.get("attributes", {}).get("init")
                    if init is None or not isinstance(init, str):
                        continue
                    bits = net["bits"]
                    for i, b in enumerate(bits):
                        if b in qbits:
                            v = init[len(init) - 1 - i] if i < len(init) else "x"
                            if v == "1":
                                why = "net %s has init 1 on a flip-flop's Q" % nname
                            elif v == "0":
                                port_init_fix.append((nname, i))
            if why is not None:
                log.append("%s: not absorbed: %s" % (tag, why))
                continue
            init_fix += port_init_fix
            ram["parameters"]["REGMODE_" + port] = "OUTREG"
            ram["connections"]["OCE" + port] = [ce]
            for pin, fname, q in ffs:
                ram["connections"][pin] = [q]
                to_delete.append(fname)
            absorbed_ports += 1
            log.append("%s: absorbed %d flip-flop(s) (%d of 18 DO bits used), OCE%s = %s" % (
                tag, len(ffs), len(used), port, "1" if ce == "1" else "net %d" % ce))
    for fname in to_delete:
        del cells[fname]
    for nname, i in init_fix:  # the bit is now the DP16KD's output (powers up 0 anyway)
        net = module["netnames"][nname]
        init = list(net["attributes"]["init"])
        init[len(init) - 1 - i] = "x"
        if set(init) <= {"x"}:
            del net["attributes"]["init"]
        else:
            net["attributes"]["init"] = "".join(init)
    return absorbed_ports, read_ports, len(rams), len(to_delete)


def main():
    if len(sys.argv) != 3:
        print(__doc__.split("\n")[0], file=sys.stderr)
        return 2
    netlist = json.load(open(sys.argv[1]))
    total = [0, 0, 0, 0]
    for mname, module in netlist.get("modules", {}).items():
        if module.get("attributes", {}).get("blackbox") or not module.get("cells"):
            continue
        log = []
        counts = process_module(mname, module, log)
        if counts[2] == 0:
            continue
        for line in log:
            print("ecp5_outreg: %s: %s" % (mname, line))
        total = [t + c for t, c in zip(total, counts)]
    print("ecp5_outreg: %d of %d DP16KD ports with used read data (of %d DP16KD) absorbed a "
          "register (%d flip-flops removed)" % tuple(total))
    with open(sys.argv[2], "w") as f:
        json.dump(netlist, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
